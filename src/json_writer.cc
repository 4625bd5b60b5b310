#include "json_writer.h"

#include <cmath>

#include "config_loader.h"
#include "number_format.h"

namespace walkopt {

void JsonWriter::NewLine() {
  out_ += "\n";
  out_.append(2 * stack_.size(), ' ');
}

void JsonWriter::BeforeValue() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!stack_.empty()) {
    if (stack_.back().count++ > 0) out_ += ",";
    NewLine();
  }
}

void JsonWriter::BeginObject() {
  BeforeValue();
  out_ += "{";
  stack_.push_back({true, 0});
}

void JsonWriter::EndObject() {
  const bool empty = stack_.back().count == 0;
  stack_.pop_back();
  if (!empty) NewLine();
  out_ += "}";
}

void JsonWriter::BeginArray() {
  BeforeValue();
  out_ += "[";
  stack_.push_back({false, 0});
}

void JsonWriter::EndArray() {
  EndObject();
  out_.back() = ']';
}

void JsonWriter::Key(const std::string& key) {
  if (stack_.back().count++ > 0) out_ += ",";
  NewLine();
  out_ += QuoteString(key) + ": ";
  after_key_ = true;
}

void JsonWriter::String(const std::string& value) {
  BeforeValue();
  out_ += QuoteString(value);
}

void JsonWriter::Number(double value) {
  BeforeValue();
  out_ += std::isfinite(value) ? FormatDouble(value) : "null";
}

void JsonWriter::Integer(long long value) {
  BeforeValue();
  out_ += std::to_string(value);
}

void JsonWriter::Bool(bool value) {
  BeforeValue();
  out_ += value ? "true" : "false";
}

void JsonWriter::Null() {
  BeforeValue();
  out_ += "null";
}

void JsonWriter::Raw(const std::string& json) {
  BeforeValue();
  std::string text = json;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  // Re-indent the nested document to the current depth.
  std::string indent = "\n" + std::string(2 * stack_.size(), ' ');
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') {
      out_ += indent;
    } else {
      out_ += text[i];
    }
  }
}

void JsonWriter::NumberArray(const std::vector<double>& values) {
  BeforeValue();
  out_ += "[";
  for (size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out_ += ", ";
    out_ += std::isfinite(values[i]) ? FormatDouble(values[i]) : "null";
  }
  out_ += "]";
}

}  // namespace walkopt
