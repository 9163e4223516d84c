// The checked YAML reading shared by the model readers (model.cpp, classifier.cpp): every yaml-cpp surprise becomes
// a ModelError naming the file and the field. Private to src/recognition.
#pragma once

#include "gesture_learning/recognition/classifier.h"
#include "yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <string>

namespace gesture_learning::recognition::detail {

// Small helpers that turn every yaml-cpp surprise into a ModelError naming the file and the field.
struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ModelError(file + ": field '" + field + "': " + what);
  }

  YAML::Node require(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    if (!parent.IsMap()) fail(field, "expected a mapping");
    const YAML::Node n = parent[key];
    if (!n) fail(field, "missing");
    return n;
  }

  double real(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a number");
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(field, "is not finite (" + n.Scalar() + ")");
    return v;
  }

  long integer(const YAML::Node& n, const std::string& field) const {
    const double v = real(n, field);
    if (std::floor(v) != v || std::abs(v) > 2147483647.0)  // a cast of 1e308 to long is undefined
      fail(field, "expected an integer in the int range, got " + n.Scalar());
    return static_cast<long>(v);
  }

  std::string text(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) fail(field, "expected a string");
    return n.Scalar();
  }

  bool flag(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || (n.Scalar() != "true" && n.Scalar() != "false"))
      fail(field, "expected true or false");
    return n.Scalar() == "true";
  }

  Eigen::VectorXd vector(const YAML::Node& n, const std::string& field, long expected = -1) const {
    if (!n.IsSequence()) fail(field, "expected a list of numbers");
    if (expected >= 0 && static_cast<long>(n.size()) != expected) {
      std::ostringstream s;
      s << "expected " << expected << " numbers, got " << n.size();
      fail(field, s.str());
    }
    Eigen::VectorXd v(n.size());
    for (std::size_t i = 0; i < n.size(); ++i) v[i] = real(n[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  // A list of [a, b] pairs -> two vectors.
  void pairs(const YAML::Node& n, const std::string& field, long expected, Eigen::VectorXd& a,
             Eigen::VectorXd& b) const {
    if (!n.IsSequence()) fail(field, "expected a list of [a, b] pairs");
    if (static_cast<long>(n.size()) != expected) {
      std::ostringstream s;
      s << "expected " << expected << " [a, b] pairs, got " << n.size();
      fail(field, s.str());
    }
    a.resize(expected);
    b.resize(expected);
    for (long i = 0; i < expected; ++i) {
      const Eigen::VectorXd p = vector(n[i], field + "[" + std::to_string(i) + "]", 2);
      a[i] = p[0];
      b[i] = p[1];
    }
  }

  void header(const YAML::Node& root, const std::string& format) const {
    if (!root.IsMap()) throw ModelError(file + ": not a YAML mapping (is it a " + format + " file?)");
    const std::string f = text(require(root, "format", "format"), "format");
    if (f != format) fail("format", "expected '" + format + "', got '" + f + "'");
    const long v = integer(require(root, "version", "version"), "version");
    if (v != 1) fail("version", "this reader knows version 1, the file has version " + std::to_string(v));
  }
};

inline YAML::Node loadYaml(const std::string& path) {
  try {
    return loadYamlFile(path);
  } catch (const YAML::Exception& e) {
    throw ModelError(path + ": not valid YAML: " + e.what());
  }
}

inline void requireFinite(const Eigen::VectorXd& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw InputError(what + ": value " + std::to_string(i) + " is not finite");
}


// The fields every classifier kind shares (class_names, inputs, pose_summary); `kind` is the file's kind.
void readClassifierCommon(const Reader& r, const YAML::Node& root, ClassifierKind& c);

// The reader of each kind (its own .cpp), after the header and the common fields were read into c.
std::unique_ptr<ClassifierKind> readRpropMlp(const Reader& r, const YAML::Node& root);
std::unique_ptr<ClassifierKind> readLda(const Reader& r, const YAML::Node& root);
std::unique_ptr<ClassifierKind> readDtwKernel(const Reader& r, const YAML::Node& root);

}  // namespace gesture_learning::recognition::detail
