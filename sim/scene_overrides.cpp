#include "sim/scene_overrides.h"

#include "sim/yaml_reader.h"

namespace tacksim::yaml {
namespace {

// a value YAML reads as the plain scalar of the same text: a word that begins with a letter
// (letters, digits and _ . + -; none of YAML's words for null) or a decimal number.
bool IsPlainWord(const std::string& v) {
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (v.empty() || v == "null" || v == "Null" || v == "NULL") return false;
  if (letter(v[0]))
    return v.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.+-") ==
           std::string::npos;
  size_t i = v[0] == '+' || v[0] == '-' ? 1 : 0;
  if (i < v.size() && v[i] == '.') ++i;
  if (i >= v.size() || !digit(v[i])) return false;  // a number: a digit first, or "." then one
  return v.find_first_not_of("0123456789.eE+-") == std::string::npos;
}

// walks a scene's fields (an archive of its Serialize lists, reading only) to the list at a key
// path ("wind.blowers", "obstacles"; "[i]" steps into element i), for its length.
class ListFinder {
 public:
  explicit ListFinder(std::vector<std::string> parts) : parts_(std::move(parts)) {}
  static constexpr size_t kNone = static_cast<size_t>(-1);
  size_t length = kNone;  // the list's length, or kNone when the path names no list

  template <class... A>
  void Scalar(A&&...) {}
  template <class... A>
  void Angle(A&&...) {}
  template <class... A>
  void Integer(A&&...) {}
  template <class... A>
  void Bool(A&&...) {}
  template <class... A>
  void String(A&&...) {}
  template <class... A>
  void Path(A&&...) {}
  void Choice(const char*, std::string&, std::initializer_list<const char*>, const char* = nullptr) {}
  template <class E>
  void Enum(const char*, E&, std::initializer_list<std::pair<E, const char*>>) {}
  template <class... A>
  void Vector(A&&...) {}
  template <class... A>
  void Numbers(A&&...) {}
  template <class T>
  void Struct(const char* name, T& obj) {
    if (depth_ < parts_.size() && parts_[depth_] == name) {
      ++depth_;
      if (depth_ < parts_.size()) obj.Serialize(*this);
      depth_ = parts_.size();  // found what the path names, or not: the walk is over
    }
  }
  void BoatFile(const char* name, BoatParams& b) { Struct(name, b); }
  template <class T>
  void List(const char* name, std::vector<T>& list) {
    if (depth_ >= parts_.size() || parts_[depth_] != name) return;
    if (depth_ + 1 == parts_.size()) {
      length = list.size();
    } else {
      const std::string& next = parts_[depth_ + 1];  // "[i]"
      const size_t i = next.size() > 2 && next[0] == '[' ? IndexOf(next) : kNone;
      if (i < list.size()) {
        depth_ += 2;
        if (depth_ < parts_.size()) list[i].Serialize(*this);
      }
    }
    depth_ = parts_.size();
  }

 private:
  std::vector<std::string> parts_;
  size_t depth_ = 0;
};

}  // namespace

YAML::Node OverrideNode(const SceneOverride& o, const std::string& where) {
  std::vector<std::string> parts;
  std::string cur;
  for (size_t i = 0; i < o.key.size(); ++i) {
    const char c = o.key[i];
    if (c == '.') {
      if (cur.empty()) Fail(where, o.key, "malformed key");
      parts.push_back(cur);
      cur.clear();
    } else if (c == '[') {
      if (!cur.empty()) parts.push_back(cur);
      const size_t close = o.key.find(']', i);
      if (close == std::string::npos || close == i + 1) Fail(where, o.key, "malformed index");
      const std::string idx = o.key.substr(i + 1, close - i - 1);
      if (idx.find_first_not_of("0123456789") != std::string::npos) Fail(where, o.key, "malformed index");
      parts.push_back("[" + idx + "]");
      cur.clear();
      i = close;
      if (i + 1 < o.key.size() && o.key[i + 1] == '.') ++i;
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(cur);
  if (parts.empty()) Fail(where, o.key, "empty key");
  YAML::Node value;
  if (IsPlainWord(o.value)) {
    value = YAML::Node(o.value);  // what YAML::Load makes of it, without its parser (10 µs a key)
  } else {
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception&) {
      value = YAML::Node(o.value);
    }
  }
  if (!value.IsScalar()) Fail(where, o.key, "--set takes a scalar value");
  YAML::Node node = value;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node m(YAML::NodeType::Map);
    m[*it] = node;
    node = m;
  }
  return node;
}

void ExpandStars(const SceneOverride& o, const Scene& scene, const std::string& where,
                 std::vector<SceneOverride>* out) {
  const size_t star = o.key.find("[*]");
  if (star == std::string::npos) {
    out->push_back(o);
    return;
  }
  // the list's path as names and "[i]"s, found in the resolved scene's fields.
  const std::string list = o.key.substr(0, star);
  std::vector<std::string> parts;
  std::string name;
  for (size_t i = 0; i <= list.size(); ++i) {
    if (i == list.size() || list[i] == '.' || list[i] == '[') {
      if (!name.empty()) parts.push_back(name);
      name.clear();
      if (i < list.size() && list[i] == '[') {
        const size_t close = list.find(']', i);
        if (close == std::string::npos) Fail(where, o.key, "malformed index");
        const std::string digits = list.substr(i + 1, close - i - 1);
        if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
          Fail(where, o.key, "malformed index");
        parts.push_back(list.substr(i, close - i + 1));
        i = close;
      }
    } else {
      name += list[i];
    }
  }
  ListFinder finder(parts);
  if (!parts.empty()) const_cast<Scene&>(scene).Serialize(finder);  // the finder only reads
  if (finder.length == ListFinder::kNone) Fail(where, o.key, list + " is not a list of the scene");
  if (finder.length == 0) Fail(where, o.key, list + " is empty: [*] has nothing to set");
  for (size_t i = 0; i < finder.length; ++i) {
    SceneOverride one = o;
    one.key.replace(star, 3, "[" + std::to_string(i) + "]");
    ExpandStars(one, scene, where, out);
  }
}

}  // namespace tacksim::yaml
