// A minimal PNG decoder for tests: 8-bit RGB or RGBA, not interlaced (what
// Chromium's --screenshot writes), with its own inflate (RFC 1951, after
// Mark Adler's puff.c) so that tests need no image library.
//
//   PngImage image;
//   std::string error;
//   if (!ReadPng(bytes, &image, &error)) FAIL() << error;
//   image.Pixel(x, y)  // 0xRRGGBB
#ifndef WALKOPT_TESTS_PNG_READER_H_
#define WALKOPT_TESTS_PNG_READER_H_

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace walkopt {
namespace testing_png {

class BitReader {
 public:
  BitReader(const std::vector<uint8_t>& data, size_t start)
      : data_(data), pos_(start) {}
  bool Bits(int need, int* value) {
    long bits = buffer_;
    while (count_ < need) {
      if (pos_ >= data_.size()) return false;
      bits |= static_cast<long>(data_[pos_++]) << count_;
      count_ += 8;
    }
    buffer_ = static_cast<int>(bits >> need);
    count_ -= need;
    *value = static_cast<int>(bits & ((1L << need) - 1));
    return true;
  }
  void AlignToByte() {
    buffer_ = 0;
    count_ = 0;
  }
  bool Byte(int* value) {
    if (pos_ >= data_.size()) return false;
    *value = data_[pos_++];
    return true;
  }

 private:
  const std::vector<uint8_t>& data_;
  size_t pos_;
  int buffer_ = 0;
  int count_ = 0;
};

struct Huffman {
  std::vector<short> count = std::vector<short>(16, 0);
  std::vector<short> symbol;
};

inline void BuildHuffman(const std::vector<short>& lengths, Huffman* h) {
  h->count.assign(16, 0);
  h->symbol.assign(lengths.size(), 0);
  for (short l : lengths) h->count[l]++;
  std::vector<short> offsets(16, 0);
  for (int len = 1; len < 15; ++len) {
    offsets[len + 1] = offsets[len] + h->count[len];
  }
  for (size_t s = 0; s < lengths.size(); ++s) {
    if (lengths[s] != 0)
      h->symbol[offsets[lengths[s]]++] = static_cast<short>(s);
  }
}

inline bool Decode(BitReader* in, const Huffman& h, int* symbol) {
  int code = 0, first = 0, index = 0;
  for (int len = 1; len <= 15; ++len) {
    int bit = 0;
    if (!in->Bits(1, &bit)) return false;
    code |= bit;
    const int count = h.count[len];
    if (code - count < first) {
      *symbol = h.symbol[index + (code - first)];
      return true;
    }
    index += count;
    first += count;
    first <<= 1;
    code <<= 1;
  }
  return false;
}

inline bool InflateCodes(BitReader* in, const Huffman& lengths,
                         const Huffman& distances, std::vector<uint8_t>* out) {
  static const short kLengthBase[] = {
      3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
      31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
  static const short kLengthExtra[] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1,
                                       1, 1, 2, 2, 2, 2, 3, 3, 3, 3,
                                       4, 4, 4, 4, 5, 5, 5, 5, 0};
  static const short kDistanceBase[] = {
      1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
      33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
      1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
  static const short kDistanceExtra[] = {0, 0, 0,  0,  1,  1,  2,  2,  3,  3,
                                         4, 4, 5,  5,  6,  6,  7,  7,  8,  8,
                                         9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
  for (;;) {
    int symbol = 0;
    if (!Decode(in, lengths, &symbol)) return false;
    if (symbol < 256) {
      out->push_back(static_cast<uint8_t>(symbol));
    } else if (symbol == 256) {
      return true;
    } else {
      symbol -= 257;
      if (symbol >= 29) return false;
      int extra = 0;
      if (!in->Bits(kLengthExtra[symbol], &extra)) return false;
      const int length = kLengthBase[symbol] + extra;
      if (!Decode(in, distances, &symbol) || symbol >= 30) return false;
      if (!in->Bits(kDistanceExtra[symbol], &extra)) return false;
      const size_t distance = kDistanceBase[symbol] + extra;
      if (distance > out->size()) return false;
      for (int k = 0; k < length; ++k) {
        out->push_back((*out)[out->size() - distance]);
      }
    }
  }
}

inline bool InflateStored(BitReader* in, std::vector<uint8_t>* out) {
  in->AlignToByte();
  int b[4];
  for (int& v : b) {
    if (!in->Byte(&v)) return false;
  }
  const int length = b[0] | (b[1] << 8);
  if ((length ^ 0xffff) != (b[2] | (b[3] << 8))) return false;
  for (int k = 0; k < length; ++k) {
    int v = 0;
    if (!in->Byte(&v)) return false;
    out->push_back(static_cast<uint8_t>(v));
  }
  return true;
}

inline bool InflateDynamic(BitReader* in, std::vector<uint8_t>* out) {
  static const short kOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                   11, 4,  12, 3, 13, 2, 14, 1, 15};
  int nlen = 0, ndist = 0, ncode = 0;
  if (!in->Bits(5, &nlen) || !in->Bits(5, &ndist) || !in->Bits(4, &ncode)) {
    return false;
  }
  nlen += 257;
  ndist += 1;
  ncode += 4;
  std::vector<short> code_lengths(19, 0);
  for (int k = 0; k < ncode; ++k) {
    int v = 0;
    if (!in->Bits(3, &v)) return false;
    code_lengths[kOrder[k]] = static_cast<short>(v);
  }
  Huffman code;
  BuildHuffman(code_lengths, &code);
  std::vector<short> lengths;
  while (static_cast<int>(lengths.size()) < nlen + ndist) {
    int symbol = 0;
    if (!Decode(in, code, &symbol)) return false;
    if (symbol < 16) {
      lengths.push_back(static_cast<short>(symbol));
      continue;
    }
    short value = 0;
    int repeat = 0;
    if (symbol == 16) {
      if (lengths.empty()) return false;
      value = lengths.back();
      if (!in->Bits(2, &repeat)) return false;
      repeat += 3;
    } else if (symbol == 17) {
      if (!in->Bits(3, &repeat)) return false;
      repeat += 3;
    } else {
      if (!in->Bits(7, &repeat)) return false;
      repeat += 11;
    }
    lengths.insert(lengths.end(), repeat, value);
  }
  if (static_cast<int>(lengths.size()) != nlen + ndist) return false;
  Huffman literal, distance;
  BuildHuffman(std::vector<short>(lengths.begin(), lengths.begin() + nlen),
               &literal);
  BuildHuffman(std::vector<short>(lengths.begin() + nlen, lengths.end()),
               &distance);
  return InflateCodes(in, literal, distance, out);
}

inline bool InflateFixed(BitReader* in, std::vector<uint8_t>* out) {
  std::vector<short> lengths(288);
  for (int s = 0; s < 288; ++s) {
    lengths[s] = s < 144 ? 8 : (s < 256 ? 9 : (s < 280 ? 7 : 8));
  }
  Huffman literal, distance;
  BuildHuffman(lengths, &literal);
  BuildHuffman(std::vector<short>(30, 5), &distance);
  return InflateCodes(in, literal, distance, out);
}

// A zlib stream (2-byte header, deflate blocks); the Adler-32 is not checked.
inline bool Inflate(const std::vector<uint8_t>& zlib,
                    std::vector<uint8_t>* out) {
  if (zlib.size() < 2 || (zlib[0] & 0x0f) != 8) return false;
  BitReader in(zlib, 2);
  int last = 0;
  while (!last) {
    int type = 0;
    if (!in.Bits(1, &last) || !in.Bits(2, &type)) return false;
    bool ok = false;
    if (type == 0) ok = InflateStored(&in, out);
    if (type == 1) ok = InflateFixed(&in, out);
    if (type == 2) ok = InflateDynamic(&in, out);
    if (!ok) return false;
  }
  return true;
}

}  // namespace testing_png

struct PngImage {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;  // rows top to bottom, `channels` per pixel
  uint32_t Pixel(int x, int y) const {
    const uint8_t* p = &pixels[(static_cast<size_t>(y) * width + x) * channels];
    return (uint32_t(p[0]) << 16) | (uint32_t(p[1]) << 8) | p[2];
  }
};

inline bool ReadPng(const std::string& bytes, PngImage* image,
                    std::string* error) {
  auto fail = [&](const std::string& why) {
    *error = why;
    return false;
  };
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 8 || bytes.compare(0, 8, kSignature, 8) != 0) {
    return fail("not a PNG file");
  }
  auto u32 = [&](size_t at) {
    return (uint32_t(uint8_t(bytes[at])) << 24) |
           (uint32_t(uint8_t(bytes[at + 1])) << 16) |
           (uint32_t(uint8_t(bytes[at + 2])) << 8) | uint8_t(bytes[at + 3]);
  };
  std::vector<uint8_t> compressed;
  size_t at = 8;
  bool have_header = false;
  while (at + 12 <= bytes.size()) {
    const uint32_t length = u32(at);
    const std::string type = bytes.substr(at + 4, 4);
    if (at + 12 + length > bytes.size()) return fail("truncated chunk " + type);
    const size_t data = at + 8;
    if (type == "IHDR") {
      image->width = static_cast<int>(u32(data));
      image->height = static_cast<int>(u32(data + 4));
      const int depth = uint8_t(bytes[data + 8]);
      const int colour = uint8_t(bytes[data + 9]);
      const int interlace = uint8_t(bytes[data + 12]);
      if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0) {
        return fail("unsupported PNG: depth " + std::to_string(depth) +
                    ", colour type " + std::to_string(colour) + ", interlace " +
                    std::to_string(interlace));
      }
      image->channels = colour == 2 ? 3 : 4;
      have_header = true;
    } else if (type == "IDAT") {
      compressed.insert(compressed.end(), bytes.begin() + data,
                        bytes.begin() + data + length);
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  if (!have_header || image->width <= 0 || image->height <= 0) {
    return fail("no IHDR");
  }
  std::vector<uint8_t> raw;
  if (!testing_png::Inflate(compressed, &raw)) return fail("bad zlib data");
  const size_t stride = static_cast<size_t>(image->width) * image->channels;
  if (raw.size() < (stride + 1) * image->height)
    return fail("short image data");
  image->pixels.assign(stride * image->height, 0);
  const int bpp = image->channels;
  for (int y = 0; y < image->height; ++y) {
    const uint8_t filter = raw[y * (stride + 1)];
    const uint8_t* in = &raw[y * (stride + 1) + 1];
    uint8_t* row = &image->pixels[y * stride];
    const uint8_t* up = y > 0 ? &image->pixels[(y - 1) * stride] : nullptr;
    for (size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<size_t>(bpp) ? row[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= static_cast<size_t>(bpp)) ? up[i - bpp] : 0;
      int predicted = 0;
      switch (filter) {
        case 0:
          predicted = 0;
          break;
        case 1:
          predicted = a;
          break;
        case 2:
          predicted = b;
          break;
        case 3:
          predicted = (a + b) / 2;
          break;
        case 4: {
          const int p = a + b - c;
          const int pa = std::abs(p - a), pb = std::abs(p - b),
                    pc = std::abs(p - c);
          predicted = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default:
          return fail("bad filter type " + std::to_string(filter));
      }
      row[i] = static_cast<uint8_t>(in[i] + predicted);
    }
  }
  return true;
}

}  // namespace walkopt

#endif  // WALKOPT_TESTS_PNG_READER_H_
