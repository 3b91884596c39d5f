#pragma once
// the strict YAML reading that scenes, boat files, transforms and campaign manifests share: one
// document of UTF-8 text, every key known, none twice, numbers plain and in their range, each
// value's place kept for the error line (`file:line:col: key.path: what`). A struct is read by
// walking its Serialize list (sim/scene.h's PoolParams shows the form). For sim/'s loaders and
// sim2real's manifests; not a general YAML library.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/files.h"
#include "base/suggest.h"
#include "sim/scene.h"

namespace tacksim::yaml {

// the most elements a list (blowers, obstacles, a maze's goal rewards) may have: a pool has a
// handful of each; 200,000 obstacles took minutes and gigabytes to refuse nothing.
constexpr size_t kMaxListLength = 256;

// where a value came from, for messages: "scenes/x.yaml:12:3"; a --set flag has no lines.
inline std::string Where(const std::string& file, const YAML::Mark& m) {
  if (m.is_null() || file.rfind("--set ", 0) == 0) return file;
  return tacksim::Where(file, m.line + 1, m.column + 1);
}

[[noreturn]] inline void Fail(const std::string& where, const std::string& key, const std::string& what) {
  ThrowInputError(where, key, what);
}

// one YAML document of UTF-8 text. A syntax error names its line, never its text (the file may
// be anything: a scene names other files).
YAML::Node ParseYaml(const std::string& text, const std::string& file);

// a key as error lines show it: a tacksim key is a short name; anything else is not echoed (it
// may be a line of a file that is not a scene at all).
std::string Shown(const std::string& key);

// the plain scalar text of a number, a bool or an integer: a quoted "2.5" is a string.
inline bool IsPlain(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

// the context of one loading: which file each key path was last set from, and the files being
// extended (to catch cycles).
struct LoadContext {
  std::map<std::string, std::string> where_set;
  std::vector<std::string> stack;
  std::vector<std::filesystem::path> roots;  ///< where referenced files may be: the scene's folder, the search path
};

// a file a scene names (`extends:`, `boat.file`), relative to the naming file's folder, checked
// to lie under one of the roots; `where` and `key` name the reference in the error.
std::string ResolveReference(const std::string& dir, const std::string& name, const LoadContext& ctx,
                             const std::string& where, const std::string& key);

// the index of an override layer's "[i]" key (digits only, by OverrideNode); one past any list's
// limit when it has more digits than any index can.
size_t IndexOf(const std::string& key);

// a struct read together with one key of the same mapping that something else has dealt with
// (a scene's `extends`, a boat's `file`), so that the key is not taken for an unknown one.
template <class T>
struct WithReservedKey {
  const char* key;
  T* inner;
  template <class A>
  void Serialize(A& a) {
    std::string unused;
    a.String(key, unused);
    inner->Serialize(a);
  }
};

// applies one YAML layer onto a struct: keys present overwrite, keys absent keep their value,
// keys unknown or repeated are errors. Walks the struct's Serialize list.
class YamlReader {
 public:
  YamlReader(const YAML::Node& node, std::string file, std::string dir, std::string path,
             LoadContext* ctx, bool patch)
      : node_(node), file_(std::move(file)), dir_(std::move(dir)), path_(std::move(path)),
        ctx_(ctx), patch_(patch) {}

  // reads every field of `obj`, then rejects what the struct does not know.
  template <class T>
  void Read(T& obj) {
    if (!node_.IsMap()) Fail(Where(file_, node_.Mark()), path_, "must be a mapping");
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) Fail(Where(file_, kv.first.Mark()), path_, "a key must be a plain name");
      const std::string k = kv.first.Scalar();
      if (!seen.insert(k).second) Fail(Where(file_, kv.first.Mark()), Key(Shown(k)), "duplicate key");
    }
    obj.Serialize(*this);
    for (const auto& kv : node_) {
      const std::string k = kv.first.Scalar();
      if (known_.count(k)) continue;
      const std::string near = ClosestMatch(k, std::vector<std::string>(known_.begin(), known_.end()));
      Fail(Where(file_, kv.first.Mark()), Key(Shown(k)),
           near.empty() ? "unknown key" : "unknown key (did you mean " + near + "?)");
    }
  }

  void Scalar(const char* name, double& v, const Range& r) {
    const YAML::Node n = Child(name);
    if (!n) return;
    const double x = AsDouble(n, name);
    if (!r.Contains(x)) Fail(Where(file_, n.Mark()), Key(name), r.Describe());
    v = x;
  }
  void Angle(const char* name, double& v_rad, const Range& r_deg) {
    double deg = v_rad * kRadToDeg;
    Scalar(name, deg, r_deg);
    if (Child(name)) v_rad = deg * kDegToRad;
  }
  void Integer(const char* name, int& v, const Range& r) {
    const YAML::Node n = Child(name);
    if (!n) return;
    const std::string& t = n.Scalar();
    const size_t digits = !t.empty() && (t[0] == '-' || t[0] == '+') ? 1 : 0;  // after an optional sign
    if (!IsPlain(n) || t.size() <= digits || t.size() > 12 ||
        t.find_first_not_of("0123456789", digits) != std::string::npos)
      Fail(Where(file_, n.Mark()), Key(name), "must be an integer (digits, no decimal point)");
    const double x = std::stod(t);
    if (!r.Contains(x)) Fail(Where(file_, n.Mark()), Key(name), r.Describe());
    v = static_cast<int>(x);
  }
  // a key of this mapping that the caller reads itself.
  void Known(const char* name) { known_.insert(name); }
  // a seed: digits, at most 2^53 (every seed exact in a double and in JSON, as --seed).
  void Seed(const char* name, uint64_t& v) {
    const YAML::Node n = Child(name);
    if (!n) return;
    const std::string& t = n.Scalar();
    if (!IsPlain(n) || t.empty() || t.size() > 16 || t.find_first_not_of("0123456789") != std::string::npos ||
        std::stoull(t) > (uint64_t{1} << 53))
      Fail(Where(file_, n.Mark()), Key(name), "must be a seed: an integer in [0, 2^53] (digits)");
    v = std::stoull(t);
  }
  void Bool(const char* name, bool& v, const char* /*why*/ = nullptr) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (!IsPlain(n) || (n.Scalar() != "true" && n.Scalar() != "false"))
      Fail(Where(file_, n.Mark()), Key(name), "must be true or false");
    v = n.Scalar() == "true";
  }
  void String(const char* name, std::string& v) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (!n.IsScalar()) Fail(Where(file_, n.Mark()), Key(name), "must be a string");
    if (n.Scalar().size() > 4096) Fail(Where(file_, n.Mark()), Key(name), "is over 4096 characters");
    v = n.Scalar();
  }
  /// A file the scene names, relative to this file's folder (within the roots, as extends:),
  /// which must exist; kept resolved.
  void Path(const char* name, std::string& v) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (!IsPlain(n) || n.Scalar().empty()) Fail(Where(file_, n.Mark()), Key(name), "must be a path");
    const std::string path = ResolveReference(dir_, n.Scalar(), *ctx_, Where(file_, n.Mark()), Key(name));
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) Fail(Where(file_, n.Mark()), Key(name), "cannot read file '" + path + "'");
    v = path;
  }
  void Choice(const char* name, std::string& v, std::initializer_list<const char*> options, const char* = nullptr) {
    std::string s = v;
    String(name, s);
    std::string list;
    for (const char* o : options) {
      if (s == o) {
        v = s;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    Fail(Where(file_, Child(name).Mark()), Key(name), "must be one of " + list);
  }
  template <class E>
  void Enum(const char* name, E& v, std::initializer_list<std::pair<E, const char*>> options) {
    const YAML::Node n = Child(name);
    if (!n) return;
    std::string s;
    String(name, s);
    std::string list;
    for (const auto& [value, text] : options) {
      if (s == text) {
        v = value;
        return;
      }
      list += (list.empty() ? "" : ", ") + std::string(text);
    }
    Fail(Where(file_, n.Mark()), Key(name), "must be one of " + list);
  }
  template <int N>
  void Vector(const char* name, Eigen::Matrix<double, N, 1>& v, const Range& r) {
    const YAML::Node n = Child(name);
    if (!n) return;
    // an override layer sets one element: {"[i]": value}.
    if (patch_ && n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        const size_t i = IndexOf(k);
        if (i >= static_cast<size_t>(N))
          Fail(Where(file_, kv.first.Mark()), Key(name) + k, "no such element (the vector has " + std::to_string(N) + ")");
        const double x = AsDouble(kv.second, name);
        if (!r.Contains(x)) Fail(Where(file_, kv.second.Mark()), Key(name) + k, "each element " + r.Describe());
        v[static_cast<int>(i)] = x;
      }
      return;
    }
    if (!n.IsSequence() || n.size() != N)
      Fail(Where(file_, n.Mark()), Key(name), "must be a list of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) {
      out[i] = AsDouble(n[i], name);
      if (!r.Contains(out[i])) Fail(Where(file_, n[i].Mark()), Key(name), "each element " + r.Describe());
    }
    v = out;
  }
  void Numbers(const char* name, std::vector<double>& v, const Range& r) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (!n.IsSequence() || n.size() == 0) Fail(Where(file_, n.Mark()), Key(name), "must be a list of numbers");
    CheckLength(n, name);
    std::vector<double> out;
    for (const YAML::Node& e : n) {
      out.push_back(AsDouble(e, name));
      if (!r.Contains(out.back())) Fail(Where(file_, e.Mark()), Key(name), r.Describe());
    }
    v = std::move(out);
  }
  template <class T>
  void Struct(const char* name, T& obj) {
    const YAML::Node n = Child(name);
    if (!n) return;
    YamlReader(n, file_, dir_, Key(name), ctx_, patch_).Read(obj);
  }
  // a sequence replaces the list; in an override layer, a map {"[i]": {...}} patches element i.
  template <class T>
  void List(const char* name, std::vector<T>& list) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (n.IsNull()) {
      list.clear();
      return;
    }
    if (patch_ && n.IsMap()) {
      for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        const size_t i = IndexOf(k);
        if (i >= list.size())
          Fail(Where(file_, kv.first.Mark()), Key(name) + k,
               "no such element (the list has " + std::to_string(list.size()) + ")");
        YamlReader(kv.second, file_, dir_, Key(name) + k, ctx_, patch_).Read(list[i]);
      }
      return;
    }
    if (!n.IsSequence()) Fail(Where(file_, n.Mark()), Key(name), "must be a list");
    CheckLength(n, name);
    std::vector<T> out(n.size());
    for (size_t i = 0; i < n.size(); ++i) {
      YamlReader(n[i], file_, dir_, Key(name) + "[" + std::to_string(i) + "]", ctx_, patch_)
          .Read(out[i]);
    }
    list = std::move(out);
  }
  // the boat: `file:` names a boat YAML (relative to this file) read first, then the other keys
  // of this mapping override it.
  void BoatFile(const char* name, BoatParams& boat) {
    const YAML::Node n = Child(name);
    if (!n) return;
    if (!n.IsMap()) Fail(Where(file_, n.Mark()), Key(name), "must be a mapping");
    for (const auto& kv : n) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "file") {
        if (!kv.second.IsScalar()) Fail(Where(file_, kv.second.Mark()), Key("boat.file"), "must be a path");
        const std::string path =
            ResolveReference(dir_, kv.second.Scalar(), *ctx_, Where(file_, kv.second.Mark()), Key(name) + ".file");
        const std::string text =
            ReadTextFile(path, Where(file_, kv.second.Mark()) + ": " + Key(name) + ".file", kMaxSceneFileBytes);
        YAML::Node bn = ParseYaml(text, path);
        BoatParams b;
        YamlReader(bn, path, std::filesystem::path(path).parent_path().string(), Key(name), ctx_, false).Read(b);
        boat = b;
      }
    }
    // the other keys of this mapping override the file.
    WithReservedKey<BoatParams> wrapper{"file", &boat};
    YamlReader(n, file_, dir_, Key(name), ctx_, patch_).Read(wrapper);
  }

 private:
  std::string Key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

  YAML::Node Child(const char* name) {
    known_.insert(name);
    // looked up through a const node: yaml-cpp's non-const operator[] adds an empty node for
    // every name asked for and not there (a scene's many keys made each override cost 40 µs).
    const YAML::Node n = static_cast<const YAML::Node&>(node_)[name];
    if (n) ctx_->where_set[Key(name)] = Where(file_, n.Mark());
    return n;
  }

  void CheckLength(const YAML::Node& n, const char* name) {
    if (n.size() > kMaxListLength)
      Fail(Where(file_, n.Mark()), Key(name),
           "has " + std::to_string(n.size()) + " elements; the limit is " + std::to_string(kMaxListLength));
  }

  double AsDouble(const YAML::Node& n, const std::string& name) {
    double x = 0.0;
    if (n.IsScalar() && !IsPlain(n)) Fail(Where(file_, n.Mark()), Key(name), "must be a number, not a quoted string");
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, x))
      Fail(Where(file_, n.Mark()), Key(name), "must be a number");
    if (!std::isfinite(x)) Fail(Where(file_, n.Mark()), Key(name), "must be finite");
    return x;
  }

  YAML::Node node_;
  std::string file_, dir_, path_;
  LoadContext* ctx_;
  bool patch_;
  std::set<std::string> known_;
};

}  // namespace tacksim::yaml
