// The trajectory writers: the HDF5 file read back through the HDF5 C API, the
// decimation rule of --log-every, the format choice of --format auto.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <zlib.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <random>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "flocksim/batch.hpp"
#include "flocksim/output.hpp"
#include "flocksim/trajectory_hdf5.hpp"
#include "io/csv_number.hpp"
#include "test_helpers.hpp"

using namespace flocksim;
namespace fs = std::filesystem;

namespace {

// Method B, three robots, a sphere (finite clearance), goal reached at step 28.
constexpr const char* kSmallRun = R"(
name: small
controller: leader_flocking
time: {dt: 1.0, max_steps: 200}
world:
  obstacles:
    - sphere: {center: [30, 15, 0], radius: 2}
swarm:
  count: 3
  max_speed: 3.0
  process_noise_sigma: 0.0
  deployment:
    positions: [[-2, 0, 0], [0, 2, 0], [0, 0, 0]]
mission: {goal: [60, 0, 0]}
# Kim's point agents: the run these cases pin (its length, 2 m starts) predates the body separation.
leader_flocking: {separation: {enabled: "off", leader_lockstep: "off"}}
)";

struct Recorded {
  std::vector<int> steps;
  std::vector<std::vector<Vec3>> positions;
  std::vector<std::vector<double>> headings;
  std::vector<std::vector<double>> status;  // robot-major, row of N × C
  std::vector<std::string> columns;
};

Recorded run_recorded(const Scenario& s, TrajectoryWriter* log) {
  Recorded r;
  run_once(s, 1, log, [&](const Simulation& sim) {
    r.steps.push_back(sim.step_index());
    r.positions.push_back(sim.positions());
    r.headings.push_back(sim.headings());
    std::vector<double> row;
    for (int i = 0; i < static_cast<int>(sim.positions().size()); ++i)
      for (double v : sim.status(i)) row.push_back(v);
    r.status.push_back(row);
    r.columns = sim.status_columns();
  });
  return r;
}

// A dataset's extent.
std::vector<hsize_t> dims_of(hid_t file, const char* name) {
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t space = H5Dget_space(d);
  std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  H5Sclose(space);
  H5Dclose(d);
  return dims;
}

template <class T>
std::vector<T> read_all(hid_t file, const char* name, hid_t type) {
  std::size_t n = 1;
  for (hsize_t d : dims_of(file, name)) n *= d;
  std::vector<T> out(n);
  const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
  EXPECT_GE(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << name;
  H5Dclose(d);
  return out;
}

template <class T>
T read_attribute(hid_t obj, const char* name, hid_t type) {
  T v{};
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  H5Aread(a, type, &v);
  H5Aclose(a);
  return v;
}

std::vector<std::string> read_strings(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t space = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  std::vector<char*> raw(static_cast<std::size_t>(n));
  H5Aread(a, type, raw.data());
  std::vector<std::string> out(raw.begin(), raw.end());
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, raw.data());
  H5Tclose(type);
  H5Sclose(space);
  H5Aclose(a);
  return out;
}

}  // namespace

// trajectory.csv's numbers are written without fmt's format strings; the bytes
// must be fmt's: random values over many magnitudes, exact ties of the 6th and
// 3rd decimal (k + 1/2)·2⁻ᵐ, values a hair either side of a tie, signed zeros,
// tiny and huge values, and the status columns' integers and fractions.
TEST(Trajectory, CsvNumbersAreFmtsBytes) {
  std::mt19937_64 gen(20261223);
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-7, -1e-7, 4e-7, -4e-7, 5e-7, -5e-7, 1e-300, -1e-300,
                                5e-324, 0.0078125, -0.0078125, 0.0005, 0.0015, 2.5e-6, 999999999.9999995, 1e9,
                                -1e9, 1.5e15, 123456.7890125, 0.1, 0.2, 0.3, 1.0 / 3.0, 2.0 / 3.0, 1e22, -1e22};
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 40);
  for (int k = 0; k < 200000; ++k) values.push_back(std::ldexp(unit(gen), exponent(gen)));
  // Exact ties: for odd m, (m / 2^7)·10^6 = 7812.5·m and (m / 2^4)·10^3 = 62.5·m; and their neighbours.
  for (int m = 1; m < 4000; m += 2) {
    const double tie = m / 128.0;
    values.push_back(tie);
    values.push_back(-tie);
    values.push_back(std::nextafter(tie, 0.0));
    values.push_back(std::nextafter(tie, 1.0));
    values.push_back(m / 16.0);
  }
  for (double x : values) {
    std::string a, b;
    flocksim::csv::append_fixed<6>(a, x);
    ASSERT_EQ(a, fmt::format("{:.6f}", x)) << std::hexfloat << x;
    a.clear();
    flocksim::csv::append_fixed<3>(a, x);
    ASSERT_EQ(a, fmt::format("{:.3f}", x)) << std::hexfloat << x;
    a.clear();
    flocksim::csv::append_general(a, x);
    ASSERT_EQ(a, fmt::format("{:g}", x)) << std::hexfloat << x;
    flocksim::csv::append_general(b, std::round(x * 1000.0));
    ASSERT_EQ(b, fmt::format("{:g}", std::round(x * 1000.0))) << std::hexfloat << x;
  }
  // {:g}'s fixed-point forms at the edges: exact ties at six digits (to even on
  // the binary value), rounding up into the next decade or out of fixed
  // notation, and the smallest and largest exponents.
  for (double x : {0.0, -0.0, 12.0, -12.0, 999999.0, -999999.0, 1e6, 1234567.0, 0.5, 100000.5, 100001.5, -123456.5,
                   12345.25, 1234.125, 0.0001, 0.00009999995, 0.0000999999, 1e-4, 9.999995, 9.9999949, 99999.95,
                   999999.4, 999999.6, 0.1, 1.0 / 7.0, -2.0 / 3.0, 3.14159265, 0.000123456789, 1.5, 10.25}) {
    std::string a;
    flocksim::csv::append_general(a, x);
    EXPECT_EQ(a, fmt::format("{:g}", x)) << x;
  }
}

TEST(Trajectory, DecimationKeepsStepZeroEveryKthAndTheLast) {
  CsvTrajectoryWriter w((test_util::fresh_dir("traj_rule") / "t.csv").string(), 5);
  EXPECT_TRUE(w.keeps(0, false));
  EXPECT_FALSE(w.keeps(1, false));
  EXPECT_FALSE(w.keeps(4, false));
  EXPECT_TRUE(w.keeps(5, false));
  EXPECT_TRUE(w.keeps(10, false));
  EXPECT_TRUE(w.keeps(13, true));
  EXPECT_THROW(CsvTrajectoryWriter((test_util::fresh_dir("traj_rule0") / "t.csv").string(), 0), std::invalid_argument);
}

TEST(Trajectory, AutoFormatSwitchesToHdf5AboveAMillionRows) {
  EXPECT_EQ(parse_trajectory_format("csv"), TrajectoryFormat::Csv);
  EXPECT_EQ(parse_trajectory_format("hdf5"), TrajectoryFormat::Hdf5);
  EXPECT_THROW(parse_trajectory_format("h5"), std::invalid_argument);
  // 10 robots × 1000 steps: 10^4 rows.
  EXPECT_EQ(resolve_trajectory_format(TrajectoryFormat::Auto, 10, 1000, 1), TrajectoryFormat::Csv);
  // 999 robots × 2000 steps: 2·10^6 rows; at --log-every 100, 2.2·10^4.
  EXPECT_EQ(resolve_trajectory_format(TrajectoryFormat::Auto, 999, 2000, 1), TrajectoryFormat::Hdf5);
  EXPECT_EQ(resolve_trajectory_format(TrajectoryFormat::Auto, 999, 2000, 100), TrajectoryFormat::Csv);
  // From 1000 robots on HDF5 whatever the rows (a large run's float32 storage is HDF5's).
  EXPECT_EQ(resolve_trajectory_format(TrajectoryFormat::Auto, 1000, 10, 100), TrajectoryFormat::Hdf5);
  EXPECT_EQ(resolve_trajectory_format(TrajectoryFormat::Csv, 10000, 1000, 1), TrajectoryFormat::Csv);
  EXPECT_EQ(trajectory_file_name(TrajectoryFormat::Hdf5), "trajectory.h5");
}

TEST(Trajectory, LargeRunDefaultsDecimateAndStoreFloat32) {
  EXPECT_EQ(auto_log_every(1), 1);
  EXPECT_EQ(auto_log_every(999), 1);
  EXPECT_EQ(auto_log_every(1000), 1);
  EXPECT_EQ(auto_log_every(1001), 2);
  EXPECT_EQ(auto_log_every(10000), 10);
  EXPECT_EQ(auto_log_every(100000), 100);
  EXPECT_EQ(parse_trajectory_precision("float32"), TrajectoryPrecision::Float32);
  EXPECT_THROW(parse_trajectory_precision("half"), std::invalid_argument);
  EXPECT_EQ(resolve_trajectory_precision(TrajectoryPrecision::Auto, 999), TrajectoryPrecision::Float64);
  EXPECT_EQ(resolve_trajectory_precision(TrajectoryPrecision::Auto, 1000), TrajectoryPrecision::Float32);
  EXPECT_EQ(resolve_trajectory_precision(TrajectoryPrecision::Float64, 10000), TrajectoryPrecision::Float64);
}

TEST(Trajectory, Hdf5HoldsTheDecimatedStepsAndTheirValues) {
  const Scenario s = load_scenario_text(kSmallRun);
  const fs::path dir = test_util::fresh_dir("traj_h5");
  const std::string path = (dir / "trajectory.h5").string();
  Hdf5TrajectoryOptions o;
  o.log_every = 5;
  o.chunk_bytes = 200;  // a few steps per chunk: the file is written in several appends
  Recorded rec;
  {
    Hdf5TrajectoryWriter log(path, o);
    rec = run_recorded(s, &log);
    EXPECT_TRUE(fs::exists(path + ".partial"));
    EXPECT_FALSE(fs::exists(path));
    log.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  const int last = rec.steps.back();
  ASSERT_NE(last % 5, 0) << "the scenario should end between two kept steps, ends at " << last;
  std::vector<int> kept;
  for (int k : rec.steps)
    if (k % 5 == 0 || k == last) kept.push_back(k);

  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hsize_t t = kept.size(), n = 3, c = rec.columns.size();
  EXPECT_EQ(dims_of(f, "step"), (std::vector<hsize_t>{t}));
  EXPECT_EQ(dims_of(f, "time"), (std::vector<hsize_t>{t}));
  EXPECT_EQ(dims_of(f, "position"), (std::vector<hsize_t>{t, n, 3}));
  EXPECT_EQ(dims_of(f, "velocity"), (std::vector<hsize_t>{t, n, 3}));
  EXPECT_EQ(dims_of(f, "heading"), (std::vector<hsize_t>{t, n}));
  EXPECT_EQ(dims_of(f, "clearance"), (std::vector<hsize_t>{t, n}));
  EXPECT_EQ(dims_of(f, "status"), (std::vector<hsize_t>{t, n, c}));
  EXPECT_EQ(dims_of(f, "leader"), (std::vector<hsize_t>{n}));

  const auto steps = read_all<long long>(f, "step", H5T_NATIVE_LLONG);
  EXPECT_EQ(std::vector<int>(steps.begin(), steps.end()), kept);
  const auto time = read_all<double>(f, "time", H5T_NATIVE_DOUBLE);
  EXPECT_DOUBLE_EQ(time.back(), last * 1.0);
  const auto pos = read_all<double>(f, "position", H5T_NATIVE_DOUBLE);
  const auto heading = read_all<double>(f, "heading", H5T_NATIVE_DOUBLE);
  const auto status = read_all<double>(f, "status", H5T_NATIVE_DOUBLE);
  const auto clearance = read_all<double>(f, "clearance", H5T_NATIVE_DOUBLE);
  for (std::size_t row : {std::size_t{0}, std::size_t{1}, kept.size() - 1}) {
    const auto& p = rec.positions[static_cast<std::size_t>(kept[row])];
    for (std::size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) EXPECT_EQ(pos[(row * n + i) * 3 + a], p[i][a]) << "row " << row << " robot " << i;
      EXPECT_EQ(heading[row * n + i], rec.headings[static_cast<std::size_t>(kept[row])][i]);
      EXPECT_TRUE(std::isfinite(clearance[row * n + i]));
    }
    for (std::size_t j = 0; j < n * c; ++j)
      EXPECT_EQ(status[row * n * c + j], rec.status[static_cast<std::size_t>(kept[row])][j]);
  }
  const auto leader = read_all<unsigned char>(f, "leader", H5T_NATIVE_UCHAR);
  EXPECT_EQ(leader, (std::vector<unsigned char>{0, 0, 1}));

  const hid_t st = H5Dopen2(f, "status", H5P_DEFAULT);
  EXPECT_EQ(read_strings(st, "columns"), rec.columns);
  H5Dclose(st);
  EXPECT_EQ(read_attribute<long long>(f, "n_robots", H5T_NATIVE_LLONG), 3);
  EXPECT_EQ(read_attribute<long long>(f, "log_every", H5T_NATIVE_LLONG), 5);
  EXPECT_EQ(read_attribute<double>(f, "dt", H5T_NATIVE_DOUBLE), 1.0);
  H5Fclose(f);
}

TEST(Trajectory, Hdf5WithoutCommitLeavesNoFile) {
  const fs::path dir = test_util::fresh_dir("traj_h5_abort");
  const std::string path = (dir / "trajectory.h5").string();
  {
    Hdf5TrajectoryWriter log(path);
    const Scenario s = load_scenario_text(kSmallRun);
    Simulation sim(s.model, 1, draw_deployment(s, 1));
    log.write(sim);
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_FALSE(fs::exists(hdf5_checksum_path(path)));
  EXPECT_FALSE(fs::exists(hdf5_checksum_path(path) + ".partial"));
}

// The checksum record the readers verify before libhdf5 opens the file
// (python/flocksim_common/trajectory_h5.py; docs/fuzzing.md#corrupted-trajectoryh5).
TEST(Trajectory, Hdf5CommitWritesTheFilesSizeAndCrc32Beside) {
  const fs::path dir = test_util::fresh_dir("traj_h5_sum");
  const std::string path = (dir / "trajectory.h5").string();
  const std::string record = hdf5_checksum_path(path);
  EXPECT_EQ(record, path + ".sum");
  {
    Hdf5TrajectoryWriter log(path);
    run_recorded(load_scenario_text(kSmallRun), &log);
    EXPECT_FALSE(fs::exists(record));
    log.commit();
  }
  EXPECT_FALSE(fs::exists(record + ".partial"));
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const uLong crc = crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
  std::ifstream r(record);
  const nlohmann::json j = nlohmann::json::parse(r);
  EXPECT_EQ(j.at("format"), "flocksim-trajectory-checksum/1");
  EXPECT_EQ(j.at("file"), "trajectory.h5");
  EXPECT_EQ(j.at("bytes").get<std::uint64_t>(), bytes.size());
  EXPECT_GT(bytes.size(), 1000u);
  EXPECT_EQ(j.at("crc32"), fmt::format("{:08x}", static_cast<std::uint32_t>(crc)));
}

TEST(Trajectory, CliRejectsBadFormatAndLogEvery) {
  const std::string scenario = test_util::source_path("scenarios/kim2023/scenario1.yaml");
  const fs::path out = test_util::fresh_dir("traj_cli");
  auto r = test_util::run_cli("run \"" + scenario + "\" --format xml --out \"" + (out / "a").string() + "\"");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--format"), std::string::npos) << r.output;
  r = test_util::run_cli("run \"" + scenario + "\" --log-every 0 --out \"" + (out / "b").string() + "\"");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--log-every"), std::string::npos) << r.output;
  r = test_util::run_cli("run \"" + scenario + "\" --set time.max_steps=30 --format hdf5 --log-every 10 --out \"" +
                         (out / "c").string() + "\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "c" / "trajectory.h5"));
  EXPECT_FALSE(fs::exists(out / "c" / "trajectory.csv"));
  EXPECT_NE(r.output.find("trajectory.h5"), std::string::npos) << r.output;
  r = test_util::run_cli("run \"" + scenario + "\" --set time.max_steps=30 --format hdf5 --gzip --out \"" +
                         (out / "d").string() + "\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  {
    const hid_t f = H5Fopen((out / "d" / "trajectory.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t d = H5Dopen2(f, "position", H5P_DEFAULT);
    const hid_t plist = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_nfilters(plist), 1);  // deflate
    H5Pclose(plist);
    H5Dclose(d);
    H5Fclose(f);
  }
  // Rerun as CSV into the same directory: the stale trajectory.h5 is removed.
  r = test_util::run_cli("run \"" + scenario + "\" --set time.max_steps=30 --format csv --out \"" +
                         (out / "c").string() + "\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "c" / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(out / "c" / "trajectory.h5"));
}
