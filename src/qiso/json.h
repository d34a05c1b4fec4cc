// Copyright (c) 2026 The Quasiisothermic_layout authors.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A small ordered JSON value for report.json: objects keep their insertion order so that
// the report reads top-down in pipeline order.

#ifndef QISO_JSON_H
#define QISO_JSON_H

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace qiso {

class Json
{
public:
  enum class Kind { null, boolean, number, integer, string, array, object };

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : kind_(Kind::boolean), boolean_(b) {}
  Json(double d) : kind_(Kind::number), number_(d) {}
  Json(float d) : Json(double(d)) {}
  Json(int i) : kind_(Kind::integer), integer_(i) {}
  Json(long i) : kind_(Kind::integer), integer_(i) {}
  Json(long long i) : kind_(Kind::integer), integer_(i) {}
  Json(unsigned i) : kind_(Kind::integer), integer_(i) {}
  Json(unsigned long i) : kind_(Kind::integer), integer_(static_cast<long long>(i)) {}
  Json(unsigned long long i) : kind_(Kind::integer), integer_(static_cast<long long>(i)) {}
  Json(const char* s) : kind_(Kind::string), string_(s) {}
  Json(std::string s) : kind_(Kind::string), string_(std::move(s)) {}
  template <class T>
  Json(const std::vector<T>& values) : kind_(Kind::array)
  {
    for(const T& v : values) array_.emplace_back(v);
  }

  static Json array() { Json j; j.kind_ = Kind::array; return j; }
  static Json object() { Json j; j.kind_ = Kind::object; return j; }

  Kind kind() const { return kind_; }
  /// The value of a number or an integer; NaN for anything else.
  double number() const
  {
    if(kind_ == Kind::number) return number_;
    if(kind_ == Kind::integer) return double(integer_);
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// Object member access; inserts a null member when missing (turns null into object).
  Json& operator[](const std::string& key)
  {
    if(kind_ == Kind::null) kind_ = Kind::object;
    for(auto& member : object_)
      if(member.first == key) return member.second;
    object_.emplace_back(key, Json());
    return object_.back().second;
  }
  const Json* find(const std::string& key) const
  {
    for(const auto& member : object_)
      if(member.first == key) return &member.second;
    return nullptr;
  }
  void push_back(Json value)
  {
    if(kind_ == Kind::null) kind_ = Kind::array;
    array_.push_back(std::move(value));
  }
  std::size_t size() const { return kind_ == Kind::array ? array_.size() : object_.size(); }
  bool boolean() const { return boolean_; }                                    ///< of a boolean
  long long integer() const { return integer_; }                               ///< of an integer
  const std::vector<Json>& items() const { return array_; }                    ///< of an array
  const std::vector<std::pair<std::string, Json>>& members() const { return object_; } ///< of an object
  /// The same JSON text.
  bool operator==(const Json& other) const { return dump() == other.dump(); }

  void write(std::ostream& os, int indent = 0) const
  {
    const std::string pad(indent, ' '), pad2(indent + 2, ' ');
    switch(kind_)
    {
    case Kind::null: os << "null"; break;
    case Kind::boolean: os << (boolean_ ? "true" : "false"); break;
    case Kind::integer: os << integer_; break;
    case Kind::number:
      if(std::isfinite(number_))
      {
        std::ostringstream ss;
        ss << std::setprecision(10) << number_;
        os << ss.str();
      }
      else
        os << "null"; // JSON has no NaN or infinity
      break;
    case Kind::string: write_string(os, string_); break;
    case Kind::array:
    {
      // Arrays of scalars stay on one line; arrays of containers get one item per line.
      bool flat = true;
      for(const Json& v : array_) flat = flat && v.kind_ != Kind::array && v.kind_ != Kind::object;
      os << '[';
      for(std::size_t i = 0; i < array_.size(); ++i)
      {
        if(i) os << (flat ? ", " : ",");
        if(!flat) os << '\n' << pad2;
        array_[i].write(os, indent + 2);
      }
      if(!flat && !array_.empty()) os << '\n' << pad;
      os << ']';
      break;
    }
    case Kind::object:
      os << '{';
      for(std::size_t i = 0; i < object_.size(); ++i)
      {
        os << (i ? ",\n" : "\n") << pad2;
        write_string(os, object_[i].first);
        os << ": ";
        object_[i].second.write(os, indent + 2);
      }
      if(!object_.empty()) os << '\n' << pad;
      os << '}';
      break;
    }
  }

  std::string dump() const
  {
    std::ostringstream ss;
    write(ss);
    ss << '\n';
    return ss.str();
  }

private:
  static void write_string(std::ostream& os, const std::string& s)
  {
    os << '"';
    for(unsigned char c : s)
    {
      switch(c)
      {
      case '"': os << "\\\""; break;
      case '\\': os << "\\\\"; break;
      case '\n': os << "\\n"; break;
      case '\t': os << "\\t"; break;
      case '\r': os << "\\r"; break;
      default:
        if(c < 0x20)
          os << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
        else
          os << c;
      }
    }
    os << '"';
  }

  Kind kind_ = Kind::null;
  bool boolean_ = false;
  double number_ = 0;
  long long integer_ = 0;
  std::string string_;
  std::vector<Json> array_;
  std::vector<std::pair<std::string, Json>> object_;
};

} // namespace qiso

#endif // QISO_JSON_H
