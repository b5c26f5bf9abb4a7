#pragma once
// Typed, validated access to YAML configs. Every read names the file and the dotted key
// path in its error; finish() rejects keys that were never read (unknown keys).
//
// Every YAML text of the project is parsed by one loader (load_file, from_string), which
// refuses, as InputError(FILE, "line N" or KEY.PATH, …): invalid YAML; more than one document
// (a `---` after the first); an alias inside the node it names (`x: &a [*a]`, a cycle); more
// than kMaxYamlNodes nodes with the aliases expanded (a "billion laughs" blow-up, refused while
// parsing, before any node is built); a key that is not a scalar (`? [a, b]`, `~: 1`); a key
// twice in one mapping.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/types.hpp"

namespace pinnpc {

// The most nodes a YAML text may hold with its aliases expanded (the largest shipped config
// has a few hundred).
inline constexpr std::size_t kMaxYamlNodes = 100000;

class ConfigNode {
 public:
  // Loads FILE; throws InputError if it is missing, unreadable or refused (above).
  static ConfigNode load_file(const std::string& file);
  static ConfigNode from_string(const std::string& text, const std::string& name);
  ConfigNode(YAML::Node node, std::string file, std::string path);

  bool has(const std::string& key) const;
  bool is_map() const { return node_.IsMap(); }
  bool is_scalar() const { return node_.IsScalar(); }
  bool is_sequence() const { return node_.IsSequence(); }
  std::size_t size() const { return node_.size(); }

  double get_double(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  int get_int(const std::string& key) const;
  int get_int(const std::string& key, int fallback) const;
  bool get_bool(const std::string& key) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  std::vector<double> get_doubles(const std::string& key, std::optional<std::size_t> n = {}) const;
  Vec3 get_vec3(const std::string& key) const;
  Vec3 get_vec3(const std::string& key, const Vec3& fallback) const;

  // Required value in [lo, hi].
  double get_double_in(const std::string& key, double lo, double hi) const;
  double get_double_in(const std::string& key, double lo, double hi, double fallback) const;

  ConfigNode node(const std::string& key) const;                  // required, any kind
  std::optional<ConfigNode> node_opt(const std::string& key) const;
  ConfigNode child(const std::string& key) const;                 // required mapping
  std::optional<ConfigNode> child_opt(const std::string& key) const;
  ConfigNode element(std::size_t i) const;                          // sequence element
  // The scalar value itself (for nodes that may be a scalar or a mapping).
  std::string as_string() const;
  // The keys of this mapping in file order (none for a scalar or a list); marks none as read.
  std::vector<std::string> keys() const;
  // The YAML node itself (to copy or emit it; reads through it are not checked).
  const YAML::Node& yaml() const { return node_; }

  // Throws InputError naming the first key of this mapping that no getter read.
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  std::string key_path(const std::string& key) const;

 private:
  YAML::Node at(const std::string& key) const;  // required
  YAML::Node node_;
  std::string file_, path_;
  std::shared_ptr<std::set<std::string>> used_;
};

}  // namespace pinnpc
