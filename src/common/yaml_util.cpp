#include "common/yaml_util.hpp"

#include <filesystem>
#include <map>
#include <sstream>

namespace pinnpc {

namespace {
std::string describe(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  return "a mapping";
}

std::string join_path(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// yaml-cpp keeps every entry of a mapping, duplicates included, and a lookup returns the first:
// a repeated key would silently lose the later value. Throws InputError(file, "PATH.KEY", …).
void require_unique_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) require_unique_keys(n[i], file, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> line_of;  // key → 1-based line of its first occurrence
  for (const auto& kv : n) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : describe(kv.first);
    const int line = kv.first.Mark().line + 1;
    const auto [it, inserted] = line_of.emplace(key, line);
    if (!inserted)
      throw InputError(file, join_path(path, key),
                       "expected each key once, got it twice (" +
                           (it->second == line ? "line " + std::to_string(line)
                                               : "lines " + std::to_string(it->second) + " and " + std::to_string(line)) +
                           ")");
    require_unique_keys(kv.second, file, join_path(path, key));
  }
}
}  // namespace

ConfigNode ConfigNode::load_file(const std::string& file) {
  if (!std::filesystem::exists(file)) throw InputError(file, "", "file not found");
  if (std::filesystem::is_directory(file)) throw InputError(file, "", "expected a YAML file, got a directory");
  try {
    YAML::Node root = YAML::LoadFile(file);
    require_unique_keys(root, file, "");
    return ConfigNode(root, file, "");
  } catch (const YAML::Exception& e) {
    throw InputError(file, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
}

ConfigNode ConfigNode::from_string(const std::string& text, const std::string& name) {
  try {
    YAML::Node root = YAML::Load(text);
    require_unique_keys(root, name, "");
    return ConfigNode(root, name, "");
  } catch (const YAML::Exception& e) {
    throw InputError(name, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

std::string ConfigNode::key_path(const std::string& key) const {
  if (path_.empty()) return key;
  if (key.empty()) return path_;
  return path_ + "." + key;
}

void ConfigNode::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_, key_path(key), what);
}

bool ConfigNode::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node n = node_[key];
  return n.IsDefined() && !n.IsNull();
}

YAML::Node ConfigNode::at(const std::string& key) const {
  if (!node_.IsMap()) fail("", "expected a mapping, got " + describe(node_));
  used_->insert(key);
  const YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(key, "required key is missing");
  return n;
}

double ConfigNode::get_double(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsScalar()) fail(key, "expected a number, got " + describe(n));
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got " + describe(n));
  }
}
double ConfigNode::get_double(const std::string& key, double fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_double(key);
}

int ConfigNode::get_int(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsScalar()) fail(key, "expected an integer, got " + describe(n));
  try {
    return n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer, got " + describe(n));
  }
}
int ConfigNode::get_int(const std::string& key, int fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_int(key);
}

bool ConfigNode::get_bool(const std::string& key) const {
  const YAML::Node n = at(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(key, "expected true or false, got " + describe(n));
}
bool ConfigNode::get_bool(const std::string& key, bool fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_bool(key);
}

std::string ConfigNode::get_string(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsScalar()) fail(key, "expected a string, got " + describe(n));
  return n.Scalar();
}
std::string ConfigNode::get_string(const std::string& key, const std::string& fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_string(key);
}

std::vector<double> ConfigNode::get_doubles(const std::string& key, std::optional<std::size_t> n) const {
  const YAML::Node s = at(key);
  const std::string want = n ? "a list of " + std::to_string(*n) + " numbers" : "a list of numbers";
  if (!s.IsSequence() || (n && s.size() != *n)) fail(key, "expected " + want + ", got " + describe(s) +
                                                      (s.IsSequence() ? " of " + std::to_string(s.size()) : ""));
  std::vector<double> out;
  for (const auto& e : s) {
    try {
      out.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
      fail(key, "expected " + want + ", got element " + describe(e));
    }
  }
  return out;
}

Vec3 ConfigNode::get_vec3(const std::string& key) const {
  const auto v = get_doubles(key, 3);
  return {v[0], v[1], v[2]};
}
Vec3 ConfigNode::get_vec3(const std::string& key, const Vec3& fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_vec3(key);
}

double ConfigNode::get_double_in(const std::string& key, double lo, double hi) const {
  const double v = get_double(key);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream os;
    os << "expected a number in [" << lo << ", " << hi << "], got " << v;
    fail(key, os.str());
  }
  return v;
}
double ConfigNode::get_double_in(const std::string& key, double lo, double hi, double fallback) const {
  if (!has(key)) {
    used_->insert(key);
    return fallback;
  }
  return get_double_in(key, lo, hi);
}

ConfigNode ConfigNode::node(const std::string& key) const { return ConfigNode(at(key), file_, key_path(key)); }

std::optional<ConfigNode> ConfigNode::node_opt(const std::string& key) const {
  if (!has(key)) {
    used_->insert(key);
    return std::nullopt;
  }
  return node(key);
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsMap()) fail(key, "expected a mapping, got " + describe(n));
  return ConfigNode(n, file_, key_path(key));
}

std::optional<ConfigNode> ConfigNode::child_opt(const std::string& key) const {
  if (!has(key)) {
    used_->insert(key);
    return std::nullopt;
  }
  return child(key);
}

ConfigNode ConfigNode::element(std::size_t i) const {
  if (!node_.IsSequence() || i >= node_.size()) fail("", "expected a list with element " + std::to_string(i));
  return ConfigNode(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

std::string ConfigNode::as_string() const {
  if (!node_.IsScalar()) fail("", "expected a string, got " + describe(node_));
  return node_.Scalar();
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void ConfigNode::finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!used_->count(k)) fail(k, "unknown key");
  }
}

}  // namespace pinnpc
