// A small streaming JSON writer (walkopt writes its own JSON rather than add
// a dependency; yaml-cpp reads it back). Non-finite numbers become null,
// since JSON has no NaN or Inf; readers map null back to NaN.
#ifndef WALKOPT_SRC_JSON_WRITER_H_
#define WALKOPT_SRC_JSON_WRITER_H_

#include <string>
#include <vector>

namespace walkopt {

class JsonWriter {
 public:
  void BeginObject();
  void EndObject();
  void BeginArray();
  void EndArray();
  void Key(const std::string& key);
  void String(const std::string& value);
  void Number(double value);
  void Integer(long long value);
  void Bool(bool value);
  void Null();
  // An already formatted JSON value (e.g. a nested document).
  void Raw(const std::string& json);
  // A list of numbers on one line.
  void NumberArray(const std::vector<double>& values);

  template <typename T>
  void Field(const std::string& key, const T& value);

  // The document, ending with a newline.
  std::string str() const { return out_ + "\n"; }

 private:
  struct Level {
    bool object = false;
    int count = 0;
  };
  void BeforeValue();
  void NewLine();

  std::string out_;
  std::vector<Level> stack_;
  bool after_key_ = false;
};

template <>
inline void JsonWriter::Field(const std::string& key, const double& value) {
  Key(key);
  Number(value);
}
template <>
inline void JsonWriter::Field(const std::string& key, const int& value) {
  Key(key);
  Integer(value);
}
template <>
inline void JsonWriter::Field(const std::string& key, const bool& value) {
  Key(key);
  Bool(value);
}
template <>
inline void JsonWriter::Field(const std::string& key,
                              const std::string& value) {
  Key(key);
  String(value);
}

}  // namespace walkopt

#endif  // WALKOPT_SRC_JSON_WRITER_H_
