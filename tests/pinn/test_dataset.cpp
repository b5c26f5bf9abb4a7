// The dataset layout (pinn/dataset.hpp) on synthetic records: round trip, byte-identical
// rewrites, rejection of foreign or damaged files, training pairs and the split by instance.
#include <algorithm>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <set>

#include "pinn/dataset.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;

namespace {

std::string tmp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("pinnpc_test_dataset_" + name + "_" + std::to_string(::getpid()) + ".h5"))
      .string();
}

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A record with distinct pseudo-random values in every series.
InstanceRecord synthetic(std::int64_t index, std::size_t n, double mass, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  InstanceRecord r;
  r.index = index;
  r.seed = 1000 + index;
  r.attempt = index % 2;
  r.payload_mass_kg = mass;
  r.payload_com_offset_m = Vec3(0.01 * U(g), 0.01 * U(g), 0.0);
  r.mass_est_kg = mass + 0.1 * U(g);
  r.offset_est_m = r.payload_com_offset_m + Vec3(1e-3 * U(g), 1e-3 * U(g), 0.0);
  r.identification_time_s = 1.5;
  r.yaw0_rad = 2.95;
  r.speed_mps = 0.2;
  r.height_m = 0.38;
  r.pitch_rad = -0.05;
  r.record_start_s = 2.0;
  r.pushes = {{3.0, 0.1, Vec3(50.0, -20.0, 0.0)}};
  r.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.t[k] = 2.0 + 0.01 * static_cast<double>(k);
  for (auto* v : {&r.x, &r.x_ref, &r.u_cmd, &r.F_meas, &r.r_c, &r.q, &r.qd, &r.tau, &r.w_est, &r.w_true})
    for (double& e : *v) e = U(g);
  for (auto* v : {&r.contact, &r.stance})
    for (std::int64_t& e : *v) e = g() % 2;
  return r;
}

DatasetHeader header(std::int64_t total) {
  DatasetHeader h;
  h.config_yaml = "instances: " + std::to_string(total) + "\n";
  h.config_file = "configs/datagen/test.yaml";
  h.instances_total = total;
  h.robot = "models/kirin/kirin.xml";
  h.controller = "cmpc";
  h.identification = "opi";
  return h;
}

void write(const std::string& path, const DatasetHeader& h, const std::vector<InstanceRecord>& recs) {
  DatasetWriter w(path, h);
  for (const auto& r : recs) w.append(r);
  w.close();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Rewrites one root attribute of an existing file (for damaged-file tests).
void set_root_int_attr(const std::string& path, const char* name, long long v) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Adelete(f, name);
  const hid_t s = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, name, H5T_STD_I64LE, s, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_LLONG, &v);
  H5Aclose(a);
  H5Sclose(s);
  H5Fclose(f);
}

}  // namespace

TEST(Dataset, RoundTripsEveryFieldExactly) {
  const std::string path = tmp_path("roundtrip");
  const std::vector<InstanceRecord> recs = {synthetic(0, 50, 30.0, 1), synthetic(2, 40, 70.0, 2)};
  write(path, header(3), recs);

  const DatasetReader rd(path);
  EXPECT_EQ(rd.header().config_yaml, "instances: 3\n");
  EXPECT_EQ(rd.header().instances_total, 3);
  EXPECT_EQ(rd.header().sample_rate_hz, 100.0);
  ASSERT_EQ(rd.size(), 2u);
  EXPECT_EQ(rd.summaries()[1].index, 2);
  EXPECT_EQ(rd.summaries()[1].samples, 40);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const InstanceRecord a = rd.read(i);
    const InstanceRecord& b = recs[i];
    EXPECT_EQ(a.index, b.index);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.attempt, b.attempt);
    EXPECT_EQ(a.payload_mass_kg, b.payload_mass_kg);
    EXPECT_EQ(a.payload_com_offset_m, b.payload_com_offset_m);
    EXPECT_EQ(a.mass_est_kg, b.mass_est_kg);
    EXPECT_EQ(a.offset_est_m, b.offset_est_m);
    EXPECT_EQ(a.record_start_s, b.record_start_s);
    ASSERT_EQ(a.pushes.size(), 1u);
    EXPECT_EQ(a.pushes[0].force_W, b.pushes[0].force_W);
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.x_ref, b.x_ref);
    EXPECT_EQ(a.u_cmd, b.u_cmd);
    EXPECT_EQ(a.F_meas, b.F_meas);
    EXPECT_EQ(a.r_c, b.r_c);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.qd, b.qd);
    EXPECT_EQ(a.tau, b.tau);
    EXPECT_EQ(a.w_est, b.w_est);
    EXPECT_EQ(a.w_true, b.w_true);
    EXPECT_EQ(a.contact, b.contact);
    EXPECT_EQ(a.stance, b.stance);
  }
  EXPECT_EQ(rd.read_index(2).x, recs[1].x);
  EXPECT_NE(error_of([&] { rd.read_index(1); }).find("expected instance 1 in this file"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Dataset, SameContentGivesByteIdenticalFiles) {
  const std::string a = tmp_path("bytes_a"), b = tmp_path("bytes_b");
  const std::vector<InstanceRecord> recs = {synthetic(0, 30, 40.0, 3), synthetic(1, 30, 90.0, 4)};
  write(a, header(2), recs);
  ::sleep(1);  // HDF5's object timestamps have a resolution of one second
  write(b, header(2), recs);
  const std::string ba = file_bytes(a), bb = file_bytes(b);
  ASSERT_GT(ba.size(), 1000u);
  EXPECT_TRUE(ba == bb) << "the two writes differ";
  // Reading back and rewriting (what merge does) reproduces the file too.
  const std::string c = tmp_path("bytes_c");
  {
    const DatasetReader rd(a);
    DatasetWriter w(c, rd.header());
    for (std::size_t i = 0; i < rd.size(); ++i) w.append(rd.read(i));
    w.close();
  }
  EXPECT_TRUE(file_bytes(c) == ba);
  for (const auto& p : {a, b, c}) std::filesystem::remove(p);
}

TEST(Dataset, WriterRejectsBadRecords) {
  const std::string path = tmp_path("badrec");
  DatasetWriter w(path, header(5));
  w.append(synthetic(1, 10, 30.0, 5));
  EXPECT_NE(error_of([&] { w.append(synthetic(1, 10, 30.0, 6)); }).find("increasing index order"), std::string::npos);
  InstanceRecord r = synthetic(2, 10, 30.0, 7);
  r.x[5] = std::nan("");
  EXPECT_NE(error_of([&] { w.append(r); }).find("/instance_00002/x: expected finite values"), std::string::npos);
  r = synthetic(3, 10, 30.0, 8);
  r.u_cmd.pop_back();
  EXPECT_NE(error_of([&] { w.append(r); }).find("u_cmd: expected 10×12 values, got 119"), std::string::npos);
  r = synthetic(4, 10, 30.0, 9);
  r.contact[0] = 3;
  EXPECT_NE(error_of([&] { w.append(r); }).find("contact: expected flags 0 or 1, got 3"), std::string::npos);
  w.close();
  std::filesystem::remove(path);
}

TEST(Dataset, RejectsMissingForeignAndIncompatibleFiles) {
  const std::string missing = tmp_path("missing");
  EXPECT_EQ(error_of([&] { DatasetReader r(missing); }), missing + ": file not found");

  const std::string text = tmp_path("text");
  std::ofstream(text) << "not hdf5";
  EXPECT_EQ(error_of([&] { DatasetReader r(text); }), text + ": expected an HDF5 file");

  const std::string foreign = tmp_path("foreign");
  {
    auto f = h5::File::create(foreign);
    f.create_group("weights");
    f.set_attr("format", std::string("pinnpc-model"));
    f.close();
  }
  EXPECT_EQ(error_of([&] { DatasetReader r(foreign); }), foreign + ": /: expected format 'pinnpc-dataset', got 'pinnpc-model'");

  const std::string plain = tmp_path("plain");
  h5::File::create(plain).close();
  EXPECT_EQ(error_of([&] { DatasetReader r(plain); }),
            plain + ": /: expected a pinnpc dataset (attribute 'format'), got none");

  const std::string newer = tmp_path("newer");
  write(newer, header(1), {synthetic(0, 10, 30.0, 10)});
  set_root_int_attr(newer, "format_version", 2);
  EXPECT_EQ(error_of([&] { DatasetReader r(newer); }),
            newer + ": /: expected format_version 1, got 2 (written by an incompatible version of pinnpc)");

  const std::string count = tmp_path("count");
  write(count, header(2), {synthetic(0, 10, 30.0, 11), synthetic(1, 10, 30.0, 12)});
  set_root_int_attr(count, "instances", 3);
  EXPECT_EQ(error_of([&] { DatasetReader r(count); }),
            count + ": /: expected 3 instance groups (attribute 'instances'), got 2");

  // A series with the wrong shape.
  const std::string shape = tmp_path("shape");
  write(shape, header(1), {synthetic(0, 10, 30.0, 13)});
  {
    const hid_t f = H5Fopen(shape.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "/instance_00000/r_c", H5P_DEFAULT);
    const hsize_t dims[2] = {10, 3};
    const hid_t s = H5Screate_simple(2, dims, nullptr);
    const hid_t d = H5Dcreate2(f, "/instance_00000/r_c", H5T_IEEE_F64LE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<double> zeros(30, 0.0);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data());
    H5Dclose(d);
    H5Sclose(s);
    H5Fclose(f);
  }
  const DatasetReader rd(shape);
  EXPECT_EQ(error_of([&] { rd.read(0); }), shape + ": /instance_00000/r_c: expected 10×12, got 10×3");
  for (const auto& p : {text, foreign, plain, newer, count, shape}) std::filesystem::remove(p);
}

TEST(Dataset, PairsHoldTheWindowInputAndLabelTheStateTLater) {
  const InstanceRecord r = synthetic(7, 25, 50.0, 14);
  PairSettings s;
  s.window_samples = {1, 3};
  s.stride = 2;
  s.hold = PairHold::mean;
  TrainingPairs p;
  append_pairs(r, 100.0, s, p);
  // Starts 0, 2, …, 22 for k = 1 (s + 1 < 25) and 0, 2, …, 20 for k = 3 (s + 3 < 25).
  ASSERT_EQ(p.size(), 12u + 11u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto s0 = static_cast<std::size_t>(p.k0[i]);
    const std::size_t k = i < 12 ? 1 : 3;
    EXPECT_EQ(p.instance[i], 7);
    EXPECT_DOUBLE_EQ(p.T[i], 0.01 * static_cast<double>(k));
    for (int c = 0; c < 12; ++c) {
      EXPECT_EQ(p.x0[12 * i + c], r.x[12 * s0 + c]);
      EXPECT_EQ(p.xT[12 * i + c], r.x[12 * (s0 + k) + c]);  // the logged state T later
      EXPECT_EQ(p.r_c[12 * i + c], r.r_c[12 * s0 + c]);
      double mean = 0.0;
      for (std::size_t j = s0; j < s0 + k; ++j) mean += r.u_cmd[12 * j + c] / static_cast<double>(k);
      EXPECT_NEAR(p.u[12 * i + c], mean, 1e-15);
    }
    for (int c = 0; c < 4; ++c) {
      EXPECT_EQ(p.w[4 * i + c], r.w_est[4 * s0 + c]);
      EXPECT_EQ(p.w_true[4 * i + c], r.w_true[4 * s0 + c]);
    }
  }
  // The start hold and the measured forces.
  s.window_samples = {3};
  s.stride = 1;
  s.hold = PairHold::start;
  s.input = PairInput::measured;
  TrainingPairs q;
  append_pairs(r, 100.0, s, q);
  ASSERT_EQ(q.size(), 22u);
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int c = 0; c < 12; ++c) EXPECT_EQ(q.u[12 * i + c], r.F_meas[12 * i + c]);

  s.window_samples = {0};
  EXPECT_NE(error_of([&] { s.validate(); }).find("pairs.window_samples: expected window lengths >= 1"), std::string::npos);
}

TEST(Dataset, ReadPairsFollowsTheListedInstances) {
  const std::string path = tmp_path("pairs");
  const std::vector<InstanceRecord> recs = {synthetic(0, 12, 30.0, 15), synthetic(1, 12, 60.0, 16),
                                            synthetic(2, 12, 90.0, 17)};
  write(path, header(3), recs);
  const DatasetReader rd(path);
  PairSettings s;  // windows of 1, 2 and 3 samples
  const TrainingPairs p = read_pairs(rd, {2, 0}, s);
  ASSERT_EQ(p.size(), 2u * (11u + 10u + 9u));
  EXPECT_EQ(p.instance.front(), 2);
  EXPECT_EQ(p.instance.back(), 0);
  EXPECT_EQ(p.w_true[0], recs[2].w_true[0]);
  std::filesystem::remove(path);
}

TEST(Dataset, SplitKeepsPayloadsApartAndSpansTheRange) {
  std::vector<InstanceSummary> inst;
  for (int i = 0; i < 100; ++i) {
    InstanceSummary s;
    s.index = i;
    s.payload_mass_kg = 25.0 + 0.75 * ((i * 37) % 100);  // a permutation of 100 masses
    inst.push_back(s);
  }
  // Two instances that share a payload must land in the same part.
  inst[10].payload_mass_kg = inst[11].payload_mass_kg;
  SplitSettings ss;
  const DatasetSplit sp = split_instances(inst, ss);
  EXPECT_EQ(sp.train.size() + sp.validation.size() + sp.test.size(), 100u);
  std::set<std::int64_t> all(sp.train.begin(), sp.train.end());
  all.insert(sp.validation.begin(), sp.validation.end());
  all.insert(sp.test.begin(), sp.test.end());
  EXPECT_EQ(all.size(), 100u);
  // 99 payload groups: round(9.9) = 10 test and 10 validation groups.
  EXPECT_GE(sp.test.size(), 10u);
  EXPECT_LE(sp.test.size(), 11u);
  EXPECT_GE(sp.validation.size(), 10u);
  EXPECT_LE(sp.validation.size(), 11u);
  const auto mass = [&](std::int64_t i) { return inst[static_cast<std::size_t>(i)].payload_mass_kg; };
  std::set<double> train_masses;
  for (auto i : sp.train) train_masses.insert(mass(i));
  double lo = 1e9, hi = -1e9;
  for (auto i : sp.test) {
    EXPECT_EQ(train_masses.count(mass(i)), 0u) << "test payload " << mass(i) << " kg also in training";
    lo = std::min(lo, mass(i));
    hi = std::max(hi, mass(i));
  }
  for (auto i : sp.validation) EXPECT_EQ(train_masses.count(mass(i)), 0u);
  // Evenly spaced over the mass order: the test payloads span most of 25–100 kg.
  EXPECT_LT(lo, 25.0 + 10.0);
  EXPECT_GT(hi, 100.0 - 10.0);
  // Deterministic, and the seed moves the phase: other seeds give other test sets.
  EXPECT_EQ(split_instances(inst, ss).test, sp.test);
  std::set<std::vector<std::int64_t>> test_sets;
  for (std::int64_t seed = 1; seed <= 20; ++seed) {
    ss.seed = seed;
    test_sets.insert(split_instances(inst, ss).test);
  }
  EXPECT_GT(test_sets.size(), 3u);
  ss.test = 0.6;
  ss.validation = 0.5;
  EXPECT_NE(error_of([&] { split_instances(inst, ss); }).find("split.test: expected validation + test < 1"),
            std::string::npos);
  // A single payload stays in training.
  ss = SplitSettings{};
  const DatasetSplit one = split_instances({inst[0]}, ss);
  EXPECT_EQ(one.train.size(), 1u);
  EXPECT_TRUE(one.test.empty());

  // train_payloads: fewer training payloads, spread over the mass range; validation and
  // test unchanged.
  ss = SplitSettings{};
  ss.train_payloads = 8;
  const DatasetSplit few = split_instances(inst, ss);
  EXPECT_EQ(few.test, sp.test);
  EXPECT_EQ(few.validation, sp.validation);
  ASSERT_EQ(few.train.size(), 8u);
  double flo = 1e9, fhi = -1e9;
  for (auto i : few.train) {
    EXPECT_TRUE(std::binary_search(sp.train.begin(), sp.train.end(), i));
    flo = std::min(flo, mass(i));
    fhi = std::max(fhi, mass(i));
  }
  EXPECT_LT(flo, 25.0 + 12.0);
  EXPECT_GT(fhi, 100.0 - 12.0);
  ss.train_payloads = -1;
  EXPECT_NE(error_of([&] { split_instances(inst, ss); }).find("split.train_payloads: expected a count >= 0"),
            std::string::npos);

  // train_mass_max: nothing above it is trained or validated on; every group above it is
  // tested, beside test groups taken in range as usual.
  ss = SplitSettings{};
  ss.train_mass_max = 60.0;
  const DatasetSplit capped = split_instances(inst, ss);
  ASSERT_FALSE(capped.train.empty());
  ASSERT_FALSE(capped.validation.empty());
  for (auto i : capped.train) EXPECT_LE(mass(i), 60.0);
  for (auto i : capped.validation) EXPECT_LE(mass(i), 60.0);
  std::size_t above = 0, above_tested = 0, below_tested = 0;
  for (const auto& s : inst) above += s.payload_mass_kg > 60.0;
  for (auto i : capped.test) (mass(i) > 60.0 ? above_tested : below_tested) += 1;
  EXPECT_GT(above, 0u);
  EXPECT_EQ(above_tested, above);
  EXPECT_GT(below_tested, 0u);
  EXPECT_EQ(capped.train.size() + capped.validation.size() + capped.test.size(), inst.size());
  EXPECT_TRUE(std::is_sorted(capped.test.begin(), capped.test.end()));
  ss.train_mass_max = -1.0;
  EXPECT_NE(error_of([&] { split_instances(inst, ss); }).find("split.train_mass_max: expected a mass >= 0 kg"),
            std::string::npos);
}
