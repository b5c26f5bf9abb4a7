#include "experiments/campaigns/case_sets.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <mutex>
#include <stdexcept>

#include "common/error.hpp"
#include "common/yaml_util.hpp"

namespace pinnpc::experiments {

const std::map<std::string, std::string>& embedded_case_sets();  // case_sets_data.cpp (generated)

namespace {

bool folder_safe(const std::string& s) {
  return !s.empty() && s[0] != '.' && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '+' || ch == '-' || ch == '.';
  });
}

Eigen::Vector2d vec2(const ConfigNode& n, const std::string& key) {
  const std::vector<double> v = n.get_doubles(key, 2);
  return {v[0], v[1]};
}

TrotCase parse_case(const ConfigNode& e) {
  if (!e.is_map()) e.fail("", "expected a case mapping {name, mass, com_offset, speed, yaw[, pushes]}");
  TrotCase c;
  c.name = e.get_string("name");
  if (!folder_safe(c.name)) e.fail("name", "expected letters, digits, _ + - and . (not first), got '" + c.name + "'");
  c.mass_kg = e.get_double_in("mass", 0.0, 1000.0);
  c.offset_B_m = vec2(e, "com_offset");
  c.speed_mps = e.get_double_in("speed", -1.0, 1.0);
  c.yaw_rad = e.get_double_in("yaw", -3.2, 3.2);
  if (const auto pushes = e.node_opt("pushes")) c.pushes = parse_pushes(*pushes);
  e.finish();
  return c;
}

std::vector<TrotCase> parse_set(const std::string& name, const std::string& text) {
  const ConfigNode root = ConfigNode::from_string(text, "configs/cases/" + name + ".yaml");
  const ConfigNode list = root.node("cases");
  if (!list.is_sequence() || list.size() == 0) list.fail("", "expected a list of cases");
  std::vector<TrotCase> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    TrotCase c = parse_case(list.element(i));
    for (const TrotCase& k : out)
      if (k.name == c.name) list.element(i).fail("name", "expected each case name once, got '" + c.name + "' twice");
    out.push_back(std::move(c));
  }
  root.finish();
  return out;
}

}  // namespace

std::vector<CasePush> parse_pushes(const ConfigNode& pushes) {
  if (!pushes.is_sequence()) pushes.fail("", "expected a list of {after_trot_start, force, duration}");
  std::vector<CasePush> out;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const ConfigNode p = pushes.element(i);
    if (!p.is_map()) p.fail("", "expected a push {after_trot_start, force: [x, y], duration}");
    CasePush q;
    q.after_trot_start_s = p.get_double_in("after_trot_start", 0.0, 100.0);
    q.force_W_N = vec2(p, "force");
    q.duration_s = p.get_double_in("duration", 1e-3, 10.0);
    p.finish();
    out.push_back(q);
  }
  return out;
}

std::vector<std::string> case_set_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : embedded_case_sets()) names.push_back(name);
  return names;
}

const std::string& case_set_text(const std::string& name) {
  static const std::string none;
  const auto& sets = embedded_case_sets();
  const auto it = sets.find(name);
  return it == sets.end() ? none : it->second;
}

const std::vector<TrotCase>& case_set(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::vector<TrotCase>> parsed;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = parsed.find(name); it != parsed.end()) return it->second;
  const auto& sets = embedded_case_sets();
  const auto text = sets.find(name);
  if (text == sets.end()) {
    std::string names;
    for (const auto& [n, t] : sets) names += (names.empty() ? "" : " | ") + n;
    throw InputError("", "set", "expected one of " + names + ", got '" + name + "'");
  }
  return parsed.emplace(name, parse_set(name, text->second)).first->second;
}

const TrotCase& find_case(const std::string& set_name, const std::string& case_name) {
  for (const TrotCase& c : case_set(set_name))
    if (c.name == case_name) return c;
  throw std::out_of_range("case set " + set_name + " has no case " + case_name);
}

}  // namespace pinnpc::experiments
