#include "common/yaml_util.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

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
// a repeated key would silently lose the later value. Keys must be scalars (the getters look
// keys up by name). Throws InputError(file, "PATH.KEY", …).
void require_unique_keys(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) require_unique_keys(n[i], file, path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!n.IsMap()) return;
  std::map<std::string, int> line_of;  // key → 1-based line of its first occurrence
  for (const auto& kv : n) {
    const int line = kv.first.Mark().line + 1;
    if (!kv.first.IsScalar())
      throw InputError(file, path.empty() ? "line " + std::to_string(line) : path + " (line " + std::to_string(line) + ")",
                       "expected a scalar key, got " + describe(kv.first));
    const std::string key = kv.first.Scalar();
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

// The alias guard: one pass over the parser's events, before any node is built. Counts the
// nodes with every alias expanded (an alias adds the size of the node it names) and refuses a
// text over kMaxYamlNodes, an alias inside the node it names (a cycle: yaml-cpp would build a
// node that contains itself) and a second document.
class AliasGuard : public YAML::EventHandler {
 public:
  explicit AliasGuard(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      throw InputError(file_, "line " + std::to_string(mark.line + 1),
                       "expected one YAML document, got a second one (after '---')");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& o : open_)
      if (o.anchor == anchor)
        throw InputError(file_, "line " + std::to_string(mark.line + 1),
                         "expected an alias to a node defined before it, got an alias inside the node it names (a cycle)");
    const auto it = size_.find(anchor);
    add(mark, it == size_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t nodes_before;
  };
  void add(const YAML::Mark& mark, std::size_t n) {
    nodes_ += n;
    if (nodes_ > kMaxYamlNodes)
      throw InputError(file_, "line " + std::to_string(mark.line + 1),
                       "expected at most " + std::to_string(kMaxYamlNodes) +
                           " YAML nodes with the aliases expanded, got more (an alias blow-up)");
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    add(mark, 1);
    if (anchor) size_[anchor] = 1;
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    add(mark, 1);
    open_.push_back({anchor, nodes_ - 1});
  }
  void end() {
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor) size_[o.anchor] = nodes_ - o.nodes_before;
  }

  std::string file_;
  int documents_ = 0;
  std::size_t nodes_ = 0;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::size_t> size_;
};

// The one loader: the alias guard, then yaml-cpp's node tree, then the key checks.
ConfigNode parse_yaml(const std::string& text, const std::string& name) {
  try {
    {
      std::istringstream in(text);
      YAML::Parser parser(in);
      AliasGuard guard(name);
      while (parser.HandleNextDocument(guard)) {
      }
    }
    YAML::Node root = YAML::Load(text);
    require_unique_keys(root, name, "");
    return ConfigNode(root, name, "");
  } catch (const YAML::Exception& e) {
    throw InputError(name, "line " + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
}
}  // namespace

ConfigNode ConfigNode::load_file(const std::string& file) {
  std::error_code ec;
  if (file.empty()) throw InputError("", "", "expected a YAML file name, got an empty one");
  if (!std::filesystem::exists(file, ec)) throw InputError(file, "", "file not found");
  if (std::filesystem::is_directory(file, ec)) throw InputError(file, "", "expected a YAML file, got a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", std::string("expected a readable YAML file, got ") + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file, "", std::string("expected a readable YAML file, got ") + std::strerror(errno));
  return parse_yaml(text.str(), file);
}

ConfigNode ConfigNode::from_string(const std::string& text, const std::string& name) { return parse_yaml(text, name); }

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
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got " + describe(n));
  }
  if (!std::isfinite(v)) fail(key, "expected a finite number, got " + describe(n));
  return v;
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
  for (std::size_t i = 0; i < s.size(); ++i) {
    const YAML::Node e = s[i];
    double v = 0.0;
    try {
      v = e.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected " + want + ", got element " + describe(e));
    }
    if (!std::isfinite(v)) fail(key + "[" + std::to_string(i) + "]", "expected a finite number, got " + describe(e));
    out.push_back(v);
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
    fail(key, "expected a number in [" + format_value(lo) + ", " + format_value(hi) + "], got " + format_value(v));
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
