#pragma once
// A small JSON reader for test data (the shipped sphere sets, the example scenes): objects,
// arrays, strings (escapes \" \\ \/ \n \t only), numbers (strtod: correctly rounded, as Python's
// float()), true/false/null. Throws std::runtime_error on malformed text. Tests only.

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geodesic::testing {

struct Json {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::vector<std::pair<std::string, Json>> object;  // in the text's order

  const Json& operator[](const std::string& key) const {
    for (const auto& [k, v] : object) {
      if (k == key) return v;
    }
    throw std::runtime_error("no key '" + key + "'");
  }
  bool Has(const std::string& key) const {
    for (const auto& [k, v] : object) {
      if (k == key) return true;
    }
    return false;
  }
  const Json& operator[](size_t i) const { return array.at(i); }
  size_t size() const { return kind == Kind::kArray ? array.size() : object.size(); }
};

class JsonParser {
 public:
  explicit JsonParser(std::string text) : s_(std::move(text)) {}
  Json Parse() {
    Json v = Value();
    Space();
    if (i_ != s_.size()) Fail("trailing text");
    return v;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw std::runtime_error("JSON: " + what + " at byte " + std::to_string(i_));
  }
  void Space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t'))
      ++i_;
  }
  void Expect(char c) {
    Space();
    if (i_ >= s_.size() || s_[i_] != c) Fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string String() {
    Expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) Fail("bad escape");
        const char e = s_[i_++];
        c = e == 'n' ? '\n' : e == 't' ? '\t' : e;
        if (e != 'n' && e != 't' && e != '"' && e != '\\' && e != '/') Fail("unsupported escape");
      }
      out += c;
    }
    Expect('"');
    return out;
  }
  Json Value() {
    Space();
    if (i_ >= s_.size()) Fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      v.kind = Json::Kind::kObject;
      ++i_;
      Space();
      if (s_[i_] == '}') {
        ++i_;
        return v;
      }
      while (true) {
        std::string key = String();
        Expect(':');
        v.object.emplace_back(std::move(key), Value());
        Space();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        Expect('}');
        return v;
      }
    }
    if (c == '[') {
      v.kind = Json::Kind::kArray;
      ++i_;
      Space();
      if (s_[i_] == ']') {
        ++i_;
        return v;
      }
      while (true) {
        v.array.push_back(Value());
        Space();
        if (s_[i_] == ',') {
          ++i_;
          continue;
        }
        Expect(']');
        return v;
      }
    }
    if (c == '"') {
      v.kind = Json::Kind::kString;
      v.string = String();
      return v;
    }
    for (const char* word : {"true", "false", "null"}) {
      const std::string w(word);
      if (s_.compare(i_, w.size(), w) == 0) {
        i_ += w.size();
        v.kind = w == "null" ? Json::Kind::kNull : Json::Kind::kBool;
        v.boolean = w == "true";
        return v;
      }
    }
    char* end = nullptr;
    v.number = std::strtod(s_.c_str() + i_, &end);
    if (end == s_.c_str() + i_) Fail("bad value");
    v.kind = Json::Kind::kNumber;
    i_ = static_cast<size_t>(end - s_.c_str());
    return v;
  }

  std::string s_;
  size_t i_ = 0;
};

inline Json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::stringstream text;
  text << in.rdbuf();
  return JsonParser(text.str()).Parse();
}

}  // namespace geodesic::testing
