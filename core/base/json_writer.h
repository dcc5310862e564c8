// A small streaming JSON writer for the command line's machine-readable output.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace tendril {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out, bool pretty = true) : out_(out), pretty_(pretty) {}

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& Value(double v);  // 9 significant digits; non-finite values are written as null
  JsonWriter& Exact(double v);  // 17 significant digits: reads back to the same double
  JsonWriter& Value(long long v);
  JsonWriter& Value(int v) { return Value(static_cast<long long>(v)); }
  JsonWriter& Value(size_t v) { return Value(static_cast<long long>(v)); }
  JsonWriter& Value(bool v);
  JsonWriter& Value(const std::string& v);
  JsonWriter& Value(const char* v) { return Value(std::string(v)); }
  JsonWriter& Null();
  template <typename Vec>
  JsonWriter& Vector(const Vec& v, int n) {
    BeginArray();
    for (int i = 0; i < n; ++i) Value(static_cast<double>(v[i]));
    return EndArray();
  }
  template <typename T>
  JsonWriter& Field(const std::string& key, const T& v) {
    Key(key);
    return Value(v);
  }

  static std::string Escape(const std::string& s);

 private:
  JsonWriter& Number(double v, int digits);
  void BeforeValue();
  void Newline();
  std::ostream& out_;
  bool pretty_;
  struct Level {
    bool array;
    int count;
  };
  std::vector<Level> stack_;
  bool after_key_ = false;
};

}  // namespace tendril
