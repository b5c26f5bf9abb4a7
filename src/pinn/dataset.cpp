#include "pinn/dataset.hpp"
#include "common/random.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <tuple>

namespace pinnpc::pinn {

namespace {

constexpr int kCols12 = 12;

const char* const kStateColumns = "px,py,pz,roll,pitch,yaw,vx,vy,vz,wx,wy,wz";
const char* const kStateUnits = "m,m,m,rad,rad,rad,m/s,m/s,m/s,rad/s,rad/s,rad/s";
const char* const kFootColumns = "LF_x,LF_y,LF_z,RF_x,RF_y,RF_z,LH_x,LH_y,LH_z,RH_x,RH_y,RH_z";
const char* const kJointColumns =
    "LF_HAA,LF_HFE,LF_KFE,RF_HAA,RF_HFE,RF_KFE,LH_HAA,LH_HFE,LH_KFE,RH_HAA,RH_HFE,RH_KFE";
const char* const kLegColumns = "LF,RF,LH,RH";
const char* const kPayloadColumns = "m_p,p_x,p_y,p_z";
const char* const kPushColumns = "time,duration,fx,fy,fz";

// One per-sample series of the layout.
struct Series {
  const char* name;
  int cols;
  const char* columns;
  const char* units;
  const char* description;
};

constexpr Series kSeries[] = {
    {"x", kCols12, kStateColumns, kStateUnits, "truth state at t_k (yaw unwrapped)"},
    {"x_ref", kCols12, kStateColumns, kStateUnits, "controller reference at t_k"},
    {"u_cmd", kCols12, kFootColumns, "N", "commanded ground reaction forces on the robot, world, mean over [t_k, t_k+1)"},
    {"F_meas", kCols12, kFootColumns, "N", "simulator contact forces of the ground on the feet, world, mean over [t_k, t_k+1)"},
    {"r_c", kCols12, kFootColumns, "m", "foot contact point minus base origin, world, at t_k"},
    {"q", kCols12, kJointColumns, "rad (HAA, HFE), m (KFE)", "joint positions at t_k"},
    {"qd", kCols12, kJointColumns, "rad/s (HAA, HFE), m/s (KFE)", "joint velocities at t_k"},
    {"tau", kCols12, kJointColumns, "N m (HAA, HFE), N (KFE)", "applied joint efforts, mean over [t_k, t_k+1)"},
    {"w_est", kPayloadCols, kPayloadColumns, "kg,rad/s^2,rad/s^2,rad/s^2",
     "identified payload parameters [m_p, p = I_W^-1 (r_p x m_p g)] at the attitude of t_k"},
    {"w_true", kPayloadCols, kPayloadColumns, "kg,rad/s^2,rad/s^2,rad/s^2",
     "true payload parameters [m_p, p] at the attitude of t_k"},
};

// The vector of series i of kSeries in a (const or mutable) record.
template <class Record>
auto& series(Record& r, int i) {
  decltype(&r.x) all[] = {&r.x, &r.x_ref, &r.u_cmd, &r.F_meas, &r.r_c, &r.q, &r.qd, &r.tau, &r.w_est, &r.w_true};
  return *all[i];
}
constexpr int kNumSeries = static_cast<int>(sizeof(kSeries) / sizeof(kSeries[0]));

Vec3 vec3_attr(const h5::Group& g, const std::string& name) {
  const std::vector<double> v = g.attr_doubles(name);
  if (v.size() != 3) g.fail("", "expected attribute '" + name + "' of 3 numbers, got " + std::to_string(v.size()));
  return Vec3(v[0], v[1], v[2]);
}

std::vector<double> to_vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

double finite_attr(const h5::Group& g, const std::string& name) {
  const double v = g.attr_double(name);
  if (!std::isfinite(v)) g.fail("", "expected attribute '" + name + "' to be finite, got " + format_general(v, 9));
  return v;
}

InstanceSummary read_summary(const h5::Group& g) {
  InstanceSummary s;
  s.index = g.attr_int("index");
  s.attempt = g.attr_int("attempt");
  s.samples = g.attr_int("samples");
  if (s.index < 0) g.fail("", "expected attribute 'index' >= 0, got " + std::to_string(s.index));
  if (s.attempt < 0) g.fail("", "expected attribute 'attempt' >= 0, got " + std::to_string(s.attempt));
  if (s.samples < 0) g.fail("", "expected attribute 'samples' >= 0, got " + std::to_string(s.samples));
  s.payload_mass_kg = finite_attr(g, "payload_mass_kg");
  s.payload_com_offset_m = vec3_attr(g, "payload_com_offset_m");
  s.mass_est_kg = finite_attr(g, "mass_est_kg");
  s.offset_est_m = vec3_attr(g, "offset_est_m");
  if (g.path() != "/" + instance_group_name(s.index))
    g.fail("", "expected the group of instance " + std::to_string(s.index) + " to be named '" +
                   instance_group_name(s.index) + "'");
  return s;
}

}  // namespace

void DatasetHeader::validate(const std::string& file) const {
  const auto bad = [&](const std::string& field, const std::string& what) { throw InputError(file, field, what); };
  if (instances_total < 0) bad("instances_total", "expected a count >= 0, got " + std::to_string(instances_total));
  if (shard_count < 1) bad("shard_count", "expected a count >= 1, got " + std::to_string(shard_count));
  if (shard_index < 0 || shard_index >= shard_count)
    bad("shard_index", "expected an index in [0, " + std::to_string(shard_count - 1) + "], got " +
                           std::to_string(shard_index));
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz > 0.0))
    bad("sample_rate_hz", "expected a rate > 0 Hz, got " + format_general(sample_rate_hz, 9));
  if (seed < 0) bad("seed", "expected a seed >= 0, got " + std::to_string(seed));
}

void InstanceRecord::resize(std::size_t n) {
  t.assign(n, 0.0);
  for (int i = 0; i < kNumSeries; ++i) series(*this, i).assign(n * kSeries[i].cols, 0.0);
  contact.assign(n * kFlagCols, 0);
  stance.assign(n * kFlagCols, 0);
}

void InstanceRecord::check(const std::string& file, const std::string& group) const {
  const std::size_t n = samples();
  const auto bad = [&](const std::string& name, const std::string& what) {
    throw InputError(file, group + "/" + name, what);
  };
  for (int i = 0; i < kNumSeries; ++i) {
    const auto& s = series(*this, i);
    if (s.size() != n * kSeries[i].cols)
      bad(kSeries[i].name, "expected " + std::to_string(n) + "×" + std::to_string(kSeries[i].cols) + " values, got " +
                               std::to_string(s.size()));
    for (std::size_t j = 0; j < s.size(); ++j)
      if (!std::isfinite(s[j]))
        bad(kSeries[i].name, "expected finite values, got " + format_general(s[j], 9) + " at row " +
                                 std::to_string(j / kSeries[i].cols));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(t[k])) bad("t", "expected finite times, got " + format_general(t[k], 9) + " at row " + std::to_string(k));
    if (k > 0 && !(t[k] > t[k - 1])) bad("t", "expected increasing times, got a decrease at row " + std::to_string(k));
  }
  for (const auto* flags : {&contact, &stance}) {
    const char* name = flags == &contact ? "contact" : "stance";
    if (flags->size() != n * kFlagCols)
      bad(name, "expected " + std::to_string(n) + "×4 flags, got " + std::to_string(flags->size()));
    for (std::int64_t f : *flags)
      if (f != 0 && f != 1) bad(name, "expected flags 0 or 1, got " + std::to_string(f));
  }
  for (const PushRecord& p : pushes)
    if (!(std::isfinite(p.time_s) && std::isfinite(p.duration_s) && p.force_W.allFinite()))
      bad("pushes", "expected finite push times, durations and forces");
}

std::string instance_group_name(std::int64_t index) {
  char b[32];
  std::snprintf(b, sizeof b, "instance_%05lld", static_cast<long long>(index));
  return b;
}

// ---------------------------------------------------------------------------------------------
// Writer

DatasetWriter::DatasetWriter(const std::string& path, const DatasetHeader& header)
    : file_((header.validate(path), h5::File::create(path))), header_(header) {}

void DatasetWriter::append(const InstanceRecord& r) {
  const std::string name = instance_group_name(r.index);
  r.check(file_.file(), "/" + name);
  if (r.index <= last_index_)
    file_.fail(name, "expected instances in increasing index order, got " + std::to_string(r.index) + " after " +
                         std::to_string(last_index_));
  if (r.index < 0 || r.seed < 0 || r.attempt < 0)
    file_.fail(name, "expected index, seed and attempt >= 0");
  last_index_ = r.index;
  const std::size_t n = r.samples();
  const h5::Group g = file_.create_group(name);
  g.set_attr("index", r.index);
  g.set_attr("seed", r.seed);
  g.set_attr("attempt", r.attempt);
  g.set_attr("samples", static_cast<std::int64_t>(n));
  g.set_attr("payload_mass_kg", r.payload_mass_kg);
  g.set_attr("payload_com_offset_m", to_vec(r.payload_com_offset_m));
  g.set_attr("mass_est_kg", r.mass_est_kg);
  g.set_attr("offset_est_m", to_vec(r.offset_est_m));
  g.set_attr("identification_time_s", r.identification_time_s);
  g.set_attr("yaw0_rad", r.yaw0_rad);
  g.set_attr("speed_mps", r.speed_mps);
  g.set_attr("height_m", r.height_m);
  g.set_attr("pitch_rad", r.pitch_rad);
  g.set_attr("record_start_s", r.record_start_s);
  if (!r.gait.empty()) g.set_attr("gait", r.gait);

  g.write_vector("t", r.t);
  g.set_dataset_attr("t", "units", "s");
  g.set_dataset_attr("t", "description", "simulation time of sample k");
  for (int i = 0; i < kNumSeries; ++i) {
    const Series& s = kSeries[i];
    g.write_matrix(s.name, series(r, i).data(), n, static_cast<std::size_t>(s.cols));
    g.set_dataset_attr(s.name, "columns", s.columns);
    g.set_dataset_attr(s.name, "units", s.units);
    g.set_dataset_attr(s.name, "description", s.description);
  }
  g.write_int_matrix("contact", r.contact.data(), n, kFlagCols);
  g.set_dataset_attr("contact", "columns", kLegColumns);
  g.set_dataset_attr("contact", "description", "measured foot contact (1) at t_k");
  g.write_int_matrix("stance", r.stance.data(), n, kFlagCols);
  g.set_dataset_attr("stance", "columns", kLegColumns);
  g.set_dataset_attr("stance", "description", "planned stance (1) at t_k");
  std::vector<double> pushes;
  for (const PushRecord& p : r.pushes)
    pushes.insert(pushes.end(), {p.time_s, p.duration_s, p.force_W.x(), p.force_W.y(), p.force_W.z()});
  g.write_matrix("pushes", pushes.data(), r.pushes.size(), 5);
  g.set_dataset_attr("pushes", "columns", kPushColumns);
  g.set_dataset_attr("pushes", "units", "s,s,N,N,N");
  g.set_dataset_attr("pushes", "description", "pushes on the torso origin, world, simulation time");
  ++count_;
  replaced_ += r.attempt;
}

void DatasetWriter::close() {
  file_.set_attr("format", std::string(kDatasetFormat));
  file_.set_attr("format_version", kDatasetFormatVersion);
  file_.set_attr("generator", header_.generator);
  file_.set_attr("config", header_.config_yaml);
  file_.set_attr("config_file", header_.config_file);
  file_.set_attr("seed", header_.seed);
  file_.set_attr("instances_total", header_.instances_total);
  file_.set_attr("shard_index", header_.shard_index);
  file_.set_attr("shard_count", header_.shard_count);
  file_.set_attr("sample_rate_hz", header_.sample_rate_hz);
  file_.set_attr("robot", header_.robot);
  file_.set_attr("controller", header_.controller);
  file_.set_attr("identification", header_.identification);
  file_.set_attr("instances", count_);
  file_.set_attr("replaced", replaced_);
  file_.set_attr("state_columns", std::string(kStateColumns));
  file_.set_attr("state_units", std::string(kStateUnits));
  file_.close();
}

// ---------------------------------------------------------------------------------------------
// Reader

DatasetReader::DatasetReader(const std::string& path) : path_(path), file_(h5::File::open(path)) {
  const h5::File& f = file_;
  if (!f.has_attr("format")) f.fail("", "expected a pinnpc dataset (attribute 'format'), got none");
  const std::string format = f.attr_string("format");
  if (format != kDatasetFormat)
    f.fail("", "expected format '" + std::string(kDatasetFormat) + "', got '" + format + "'");
  const std::int64_t version = f.attr_int("format_version");
  if (version != kDatasetFormatVersion)
    f.fail("", "expected format_version " + std::to_string(kDatasetFormatVersion) + ", got " +
                   std::to_string(version) + " (written by an incompatible version of pinnpc)");
  header_.generator = f.attr_string("generator");
  header_.config_yaml = f.attr_string("config");
  header_.config_file = f.attr_string("config_file");
  header_.seed = f.attr_int("seed");
  header_.instances_total = f.attr_int("instances_total");
  header_.shard_index = f.attr_int("shard_index");
  header_.shard_count = f.attr_int("shard_count");
  header_.sample_rate_hz = f.attr_double("sample_rate_hz");
  header_.robot = f.attr_string("robot");
  header_.controller = f.attr_string("controller");
  header_.identification = f.attr_string("identification");
  header_.validate(path);

  std::int64_t replaced = 0;
  for (const std::string& name : f.children()) {
    if (name.rfind("instance_", 0) != 0) f.fail(name, "expected only instance_NNNNN groups, got '" + name + "'");
    const InstanceSummary s = read_summary(f.open_group(name));
    replaced += s.attempt;
    summaries_.push_back(s);
  }
  std::sort(summaries_.begin(), summaries_.end(),
            [](const InstanceSummary& a, const InstanceSummary& b) { return a.index < b.index; });
  const std::int64_t count = f.attr_int("instances");
  if (count != static_cast<std::int64_t>(summaries_.size()))
    f.fail("", "expected " + std::to_string(count) + " instance groups (attribute 'instances'), got " +
                   std::to_string(summaries_.size()));
  if (f.attr_int("replaced") != replaced)
    f.fail("", "expected attribute 'replaced' to equal the sum of the instances' attempts (" +
                   std::to_string(replaced) + "), got " + std::to_string(f.attr_int("replaced")));
  for (const InstanceSummary& s : summaries_)
    if (s.index >= header_.instances_total)
      f.fail(instance_group_name(s.index), "expected an index below instances_total = " +
                                               std::to_string(header_.instances_total));
}

InstanceRecord DatasetReader::read(std::size_t i) const {
  if (i >= summaries_.size())
    file_.fail("", "expected an instance position below " + std::to_string(summaries_.size()) + ", got " +
                       std::to_string(i));
  const InstanceSummary& s = summaries_[i];
  const std::string name = instance_group_name(s.index);
  const h5::Group g = file_.open_group(name);
  InstanceRecord r;
  r.index = s.index;
  r.seed = g.attr_int("seed");
  r.attempt = s.attempt;
  r.payload_mass_kg = s.payload_mass_kg;
  r.payload_com_offset_m = s.payload_com_offset_m;
  r.mass_est_kg = s.mass_est_kg;
  r.offset_est_m = s.offset_est_m;
  r.identification_time_s = finite_attr(g, "identification_time_s");
  r.yaw0_rad = finite_attr(g, "yaw0_rad");
  r.speed_mps = finite_attr(g, "speed_mps");
  r.height_m = finite_attr(g, "height_m");
  r.pitch_rad = finite_attr(g, "pitch_rad");
  r.record_start_s = finite_attr(g, "record_start_s");
  if (g.has_attr("gait")) r.gait = g.attr_string("gait");
  const auto n = static_cast<std::size_t>(s.samples);
  const auto shape = [&](const std::string& ds, std::size_t rows, std::size_t cols, std::size_t want_cols) {
    if (rows != n || cols != want_cols)
      g.fail(ds, "expected " + std::to_string(n) + "×" + std::to_string(want_cols) + ", got " + std::to_string(rows) +
                     "×" + std::to_string(cols));
  };
  std::size_t rows = 0, cols = 0;
  r.t = g.read_matrix("t", rows, cols);
  shape("t", rows, cols, 1);
  for (int k = 0; k < kNumSeries; ++k) {
    series(r, k) = g.read_matrix(kSeries[k].name, rows, cols);
    shape(kSeries[k].name, rows, cols, static_cast<std::size_t>(kSeries[k].cols));
  }
  r.contact = g.read_int_matrix("contact", rows, cols);
  shape("contact", rows, cols, kFlagCols);
  r.stance = g.read_int_matrix("stance", rows, cols);
  shape("stance", rows, cols, kFlagCols);
  const std::vector<double> pushes = g.read_matrix("pushes", rows, cols);
  if (rows > 0 && cols != 5) g.fail("pushes", "expected m×5 (time, duration, force), got " + std::to_string(cols) + " columns");
  for (std::size_t k = 0; k < rows; ++k)
    r.pushes.push_back({pushes[5 * k], pushes[5 * k + 1], Vec3(pushes[5 * k + 2], pushes[5 * k + 3], pushes[5 * k + 4])});
  r.check(path_, "/" + name);
  return r;
}

InstanceRecord DatasetReader::read_index(std::int64_t index) const {
  const auto it = std::lower_bound(summaries_.begin(), summaries_.end(), index,
                                   [](const InstanceSummary& s, std::int64_t i) { return s.index < i; });
  if (it == summaries_.end() || it->index != index)
    file_.fail(instance_group_name(index), "expected instance " + std::to_string(index) + " in this file, got nothing");
  return read(static_cast<std::size_t>(it - summaries_.begin()));
}

// ---------------------------------------------------------------------------------------------
// Pairs

void PairSettings::validate() const {
  if (window_samples.empty()) throw InputError("", "pairs.window_samples", "expected at least one window length");
  for (int k : window_samples)
    if (k < 1) throw InputError("", "pairs.window_samples", "expected window lengths >= 1 sample, got " + std::to_string(k));
  if (stride < 1) throw InputError("", "pairs.stride", "expected a stride >= 1 sample, got " + std::to_string(stride));
}

const char* to_string(PairInput v) { return v == PairInput::commanded ? "commanded" : "measured"; }
const char* to_string(PairHold v) { return v == PairHold::mean ? "mean" : "start"; }

void append_pairs(const InstanceRecord& r, double sample_rate_hz, const PairSettings& settings, TrainingPairs& out) {
  settings.validate();
  const std::size_t n = r.samples();
  const std::vector<double>& forces = settings.input == PairInput::commanded ? r.u_cmd : r.F_meas;
  for (int k : settings.window_samples) {
    const auto kk = static_cast<std::size_t>(k);
    const double T = k / sample_rate_hz;
    for (std::size_t s = 0; s + kk < n; s += static_cast<std::size_t>(settings.stride)) {
      if (settings.exclude_pushes &&
          std::any_of(r.pushes.begin(), r.pushes.end(), [&](const PushRecord& p) {
            return r.t[s] < p.time_s + p.duration_s && p.time_s < r.t[s + kk];
          }))
        continue;
      out.x0.insert(out.x0.end(), r.x.begin() + 12 * s, r.x.begin() + 12 * (s + 1));
      if (settings.hold == PairHold::start) {
        out.u.insert(out.u.end(), forces.begin() + 12 * s, forces.begin() + 12 * (s + 1));
      } else {
        for (int c = 0; c < 12; ++c) {
          double sum = 0.0;
          for (std::size_t j = s; j < s + kk; ++j) sum += forces[12 * j + c];
          out.u.push_back(sum / k);
        }
      }
      out.r_c.insert(out.r_c.end(), r.r_c.begin() + 12 * s, r.r_c.begin() + 12 * (s + 1));
      out.T.push_back(T);
      out.w.insert(out.w.end(), r.w_est.begin() + 4 * s, r.w_est.begin() + 4 * (s + 1));
      out.w_true.insert(out.w_true.end(), r.w_true.begin() + 4 * s, r.w_true.begin() + 4 * (s + 1));
      out.r_p.insert(out.r_p.end(), r.offset_est_m.data(), r.offset_est_m.data() + 3);
      out.r_p_true.insert(out.r_p_true.end(), r.payload_com_offset_m.data(), r.payload_com_offset_m.data() + 3);
      for (int leg = 0; leg < kNumLegs; ++leg) out.stance.push_back(r.stance[kNumLegs * s + leg] != 0 ? 1.0 : 0.0);
      out.xT.insert(out.xT.end(), r.x.begin() + 12 * (s + kk), r.x.begin() + 12 * (s + kk + 1));
      out.instance.push_back(r.index);
      out.k0.push_back(static_cast<std::int64_t>(s));
    }
  }
}

TrainingPairs read_pairs(const DatasetReader& reader, const std::vector<std::int64_t>& indices,
                         const PairSettings& settings) {
  settings.validate();
  TrainingPairs out;
  for (std::int64_t i : indices) append_pairs(reader.read_index(i), reader.header().sample_rate_hz, settings, out);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Split

void SplitSettings::validate() const {
  const auto fraction = [](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0.0 && v < 1.0))
      throw InputError("", std::string("split.") + field, "expected a fraction in [0, 1), got " + format_general(v, 9));
  };
  fraction("validation", validation);
  fraction("test", test);
  if (!(validation + test < 1.0))
    throw InputError("", "split.test", "expected validation + test < 1, got " + format_general(validation + test, 9));
  if (seed < 0) throw InputError("", "split.seed", "expected a seed >= 0, got " + std::to_string(seed));
  if (train_payloads < 0)
    throw InputError("", "split.train_payloads", "expected a count >= 0 (0: all), got " + std::to_string(train_payloads));
  if (!(std::isfinite(train_mass_max) && train_mass_max >= 0.0))
    throw InputError("", "split.train_mass_max", "expected a mass >= 0 kg (0: no limit), got " + format_general(train_mass_max, 9));
}

DatasetSplit split_instances(const std::vector<InstanceSummary>& instances, const SplitSettings& settings) {
  settings.validate();
  // Payload groups, sorted by (mass, offset): identical payloads share a group.
  using Key = std::tuple<double, double, double, double>;
  std::map<Key, std::vector<std::int64_t>> by_payload;
  for (const InstanceSummary& s : instances)
    by_payload[{s.payload_mass_kg, s.payload_com_offset_m.x(), s.payload_com_offset_m.y(), s.payload_com_offset_m.z()}]
        .push_back(s.index);
  std::vector<const std::vector<std::int64_t>*> groups, out_of_range;
  for (const auto& [key, members] : by_payload)
    (settings.train_mass_max > 0.0 && std::get<0>(key) > settings.train_mass_max ? out_of_range : groups)
        .push_back(&members);
  const auto G = static_cast<long>(groups.size());

  std::mt19937_64 rng(static_cast<std::uint64_t>(settings.seed));
  const auto phase = [&rng] { return uniform01(rng); };
  // Picks n of the positions `from` (in order) at evenly spaced places with a random phase.
  const auto pick = [&](std::vector<long>& from, long n, std::vector<long>& picked) {
    const double phi = phase();
    const auto m = static_cast<long>(from.size());
    std::vector<long> rest;
    std::vector<bool> take(from.size(), false);
    for (long j = 0; j < n; ++j) take[static_cast<std::size_t>(std::floor((j + phi) * m / n))] = true;
    for (long i = 0; i < m; ++i) (take[i] ? picked : rest).push_back(from[i]);
    from = std::move(rest);
  };
  // At least one group stays in training.
  const long n_test = std::max(0L, std::min(std::lround(settings.test * G), G - 1));
  const long n_val = std::max(0L, std::min(std::lround(settings.validation * G), G - n_test - 1));
  std::vector<long> remaining(G), test_pos, val_pos;
  for (long i = 0; i < G; ++i) remaining[i] = i;
  if (n_test > 0) pick(remaining, n_test, test_pos);
  if (n_val > 0) pick(remaining, n_val, val_pos);
  if (settings.train_payloads > 0 && settings.train_payloads < static_cast<std::int64_t>(remaining.size())) {
    std::vector<long> kept;
    pick(remaining, static_cast<long>(settings.train_payloads), kept);
    remaining = std::move(kept);
  }

  DatasetSplit out;
  const auto add = [&](const std::vector<long>& pos, std::vector<std::int64_t>& to) {
    for (long p : pos) to.insert(to.end(), groups[p]->begin(), groups[p]->end());
    std::sort(to.begin(), to.end());
  };
  add(test_pos, out.test);
  for (const auto* g : out_of_range) out.test.insert(out.test.end(), g->begin(), g->end());
  std::sort(out.test.begin(), out.test.end());
  add(val_pos, out.validation);
  add(remaining, out.train);
  return out;
}

}  // namespace pinnpc::pinn
