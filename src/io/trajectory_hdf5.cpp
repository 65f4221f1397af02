#include "flocksim/trajectory_hdf5.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "flocksim/build.hpp"

namespace flocksim {

namespace {

// The file's layout version; readers check it (python/flocksim_*/rundir.py).
constexpr const char* kFormat = "flocksim-trajectory/1";

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::runtime_error(fmt::format("error writing {}: HDF5 {} failed", file, what));
}

// The checksum record's layout version (python/flocksim_common/trajectory_h5.py checks it).
constexpr const char* kChecksumFormat = "flocksim-trajectory-checksum/1";

// Writes `record_partial`: the size and CRC-32 of the closed file `h5`, to be renamed `name`. The
// readers verify it before libhdf5 sees the file, because libhdf5 1.10 can hang
// on a corrupted one (docs/fuzzing.md#corrupted-trajectoryh5); CRC-32 catches
// corruption, which is all that is asked (this is no defence against forgery).
void write_checksum_record(const std::string& h5, const std::string& name, const std::string& record_partial) {
  std::ifstream in(h5, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read back " + h5);
  std::vector<char> buffer(1 << 20);
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t bytes = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    crc = crc32_z(crc, reinterpret_cast<const Bytef*>(buffer.data()), got);
    bytes += got;
  }
  if (in.bad()) throw std::runtime_error("cannot read back " + h5);
  std::ofstream out(record_partial, std::ios::binary | std::ios::trunc);
  out << fmt::format(R"({{"format": "{}", "file": "{}", "bytes": {}, "crc32": "{:08x}"}})", kChecksumFormat,
                     name, bytes, static_cast<std::uint32_t>(crc))
      << '\n';
  out.close();
  if (!out) throw std::runtime_error("cannot write " + record_partial);
}

// An HDF5 id closed by its own close function when it goes out of scope.
class Id {
 public:
  Id() = default;
  Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Id(Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept {
    std::swap(id_, o.id_);
    std::swap(close_, o.close_);
    return *this;
  }
  ~Id() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  herr_t reset() {
    herr_t r = 0;
    if (id_ >= 0) r = close_(id_);
    id_ = H5I_INVALID_HID;
    return r;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// One dataset extensible along its first axis T, with its rows buffered until a chunk is full.
template <class T>
struct Series {
  std::vector<hsize_t> row;  // dims after T
  hid_t mem_type = H5T_NATIVE_DOUBLE;
  Id dataset;
  std::vector<T> buffer;
  std::size_t row_size() const {
    std::size_t n = 1;
    for (hsize_t d : row) n *= d;
    return n;
  }
};

}  // namespace

struct Hdf5TrajectoryWriter::Impl {
  std::string path, partial, record;  // record: the checksum record of path
  Hdf5TrajectoryOptions options;
  Id file;
  bool started = false;
  hsize_t block = 1;    // chunk length along T, also the rows written at a time
  hsize_t written = 0;  // rows on disk
  hsize_t buffered = 0;
  Series<std::int64_t> step;
  Series<double> time, position, velocity, heading, clearance, status;
  Id metrics_group;              // metrics/: one dataset per column of the metrics row
  std::vector<Series<double>> metrics;
  // A sparse column's rows are only those it was computed at: its own row count
  // and a step dataset beside it (the others' rows are the file's).
  std::vector<char> sparse;
  std::vector<Series<std::int64_t>> sparse_steps;
  std::vector<hsize_t> sparse_written;

  template <class T>
  void create(Series<T>& s, const char* name, hid_t file_type, std::vector<hsize_t> row, hid_t where = -1) {
    s.row = std::move(row);
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{block};
    for (hsize_t d : s.row) {
      dims.push_back(d);
      max.push_back(d);
      chunk.push_back(d);
    }
    const int rank = static_cast<int>(dims.size());
    Id space(H5Screate_simple(rank, dims.data(), max.data()), H5Sclose);
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (!space.valid() || !dcpl.valid() || H5Pset_chunk(dcpl.get(), rank, chunk.data()) < 0) fail(partial, name);
    if (options.gzip_level > 0 && H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.gzip_level)) < 0)
      fail(partial, name);
    s.dataset = Id(H5Dcreate2(where >= 0 ? where : file.get(), name, file_type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                   H5Dclose);
    if (!s.dataset.valid()) fail(partial, fmt::format("creating dataset {}", name));
    s.buffer.reserve(block * s.row_size());
  }

  template <class T>
  void append(Series<T>& s, hsize_t rows, hsize_t at) {
    if (!s.dataset.valid() || rows == 0) return;
    std::vector<hsize_t> dims{at + rows}, start{at}, count{rows};
    for (hsize_t d : s.row) {
      dims.push_back(d);
      start.push_back(0);
      count.push_back(d);
    }
    const int rank = static_cast<int>(dims.size());
    if (H5Dset_extent(s.dataset.get(), dims.data()) < 0) fail(partial, "extending a dataset");
    Id file_space(H5Dget_space(s.dataset.get()), H5Sclose);
    Id mem_space(H5Screate_simple(rank, count.data(), nullptr), H5Sclose);
    if (!file_space.valid() || !mem_space.valid() ||
        H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dwrite(s.dataset.get(), s.mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, s.buffer.data()) < 0)
      fail(partial, "writing rows");
    s.buffer.clear();
  }

  void flush() {
    if (buffered == 0) return;
    for (Series<std::int64_t>* s : {&step}) append(*s, buffered, written);
    for (Series<double>* s : {&time, &position, &velocity, &heading, &clearance, &status}) append(*s, buffered, written);
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      if (!sparse[k]) {
        append(metrics[k], buffered, written);
        continue;
      }
      const hsize_t rows = sparse_steps[k].buffer.size();
      append(metrics[k], rows, sparse_written[k]);
      append(sparse_steps[k], rows, sparse_written[k]);
      sparse_written[k] += rows;
    }
    written += buffered;
    buffered = 0;
  }

  void close_all() {
    for (Id* id : {&step.dataset, &time.dataset, &position.dataset, &velocity.dataset, &heading.dataset,
                   &clearance.dataset, &status.dataset})
      id->reset();
    for (auto& series : metrics) series.dataset.reset();
    for (auto& series : sparse_steps) series.dataset.reset();
    metrics_group.reset();
  }
};

namespace {

void write_string_attribute(hid_t obj, const char* name, const std::vector<std::string>& values, bool scalar,
                            const std::string& file) {
  Id type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 || H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0)
    fail(file, name);
  const hsize_t n = values.size();
  Id space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), ptrs.data()) < 0) fail(file, fmt::format("attribute {}", name));
}

template <class T>
void write_number_attribute(hid_t obj, const char* name, hid_t type, T value, const std::string& file) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id attr(H5Acreate2(obj, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), type, &value) < 0) fail(file, fmt::format("attribute {}", name));
}

// "flocksim 0.1.0" of the build fingerprint "flocksim 0.1.0; sources ...".
std::string flocksim_version() {
  const std::string_view f = build_fingerprint();
  return std::string(f.substr(0, f.find(';')));
}

}  // namespace

Hdf5TrajectoryWriter::Hdf5TrajectoryWriter(std::string path, Hdf5TrajectoryOptions options)
    : TrajectoryWriter(options.log_every), impl_(std::make_unique<Impl>()) {
  if (options.gzip_level < 0 || options.gzip_level > 9)
    throw std::invalid_argument(fmt::format("gzip level must be 0..9, got {}", options.gzip_level));
  impl_->path = std::move(path);
  impl_->partial = impl_->path + ".partial";
  impl_->record = hdf5_checksum_path(impl_->path);
  impl_->options = options;
  // Failures are reported by the exceptions below, not by HDF5's stack dumps on stderr.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  impl_->file = Id(H5Fcreate(impl_->partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!impl_->file.valid()) throw std::runtime_error("cannot write " + impl_->partial);
}

Hdf5TrajectoryWriter::~Hdf5TrajectoryWriter() {
  if (!impl_->file.valid()) return;
  impl_->close_all();
  impl_->file.reset();
  std::remove(impl_->partial.c_str());
  std::remove((impl_->record + ".partial").c_str());
}

void Hdf5TrajectoryWriter::write_metrics(const Simulation& sim, const std::vector<std::string>& columns,
                                         const std::vector<double>& values, const std::vector<char>& sparse) {
  Impl& m = *impl_;
  start(sim);
  if (!m.metrics_group.valid()) {
    // Rows of metrics/* are the file's rows: their step and time are /step and /time.
    m.metrics_group = Id(H5Gcreate2(m.file.get(), "metrics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    if (!m.metrics_group.valid()) fail(m.partial, "creating group metrics");
    write_string_attribute(m.metrics_group.get(), "columns", columns, false, m.partial);
    std::vector<std::string> sparse_names;
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (sparse[k]) sparse_names.push_back(columns[k]);
    // Only when there is one: a reader without the attribute reads every column as dense.
    if (!sparse_names.empty()) write_string_attribute(m.metrics_group.get(), "sparse_columns", sparse_names, false, m.partial);
    m.metrics.resize(columns.size());
    m.sparse = sparse;
    m.sparse_steps.resize(columns.size());
    m.sparse_written.assign(columns.size(), 0);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      m.create(m.metrics[k], columns[k].c_str(), H5T_IEEE_F64LE, {}, m.metrics_group.get());
      if (!sparse[k]) continue;
      m.sparse_steps[k].mem_type = H5T_NATIVE_INT64;
      m.create(m.sparse_steps[k], (columns[k] + "_step").c_str(), H5T_STD_I64LE, {}, m.metrics_group.get());
    }
  }
  for (std::size_t k = 0; k < m.metrics.size() && k < values.size(); ++k) {
    if (m.sparse[k]) {
      if (std::isnan(values[k])) continue;  // not computed at this step: no row
      m.sparse_steps[k].buffer.push_back(sim.step_index());
    }
    m.metrics[k].buffer.push_back(values[k]);
  }
}

void Hdf5TrajectoryWriter::start(const Simulation& sim) {
  Impl& m = *impl_;
  const auto& robots = sim.model().robots;
  const std::size_t n = sim.positions().size();
  const std::size_t c = sim.status_columns().size();
  if (!m.started) {
    m.started = true;
    const std::size_t widest = 8 * n * std::max<std::size_t>(3, c);
    m.block = std::max<hsize_t>(1, m.options.chunk_bytes / std::max<std::size_t>(1, widest));
    if (m.options.expected_rows > 0) m.block = std::min<hsize_t>(m.block, m.options.expected_rows);
    const hid_t f = m.file.get();
    write_string_attribute(f, "format", {kFormat}, true, m.partial);
    write_string_attribute(f, "controller", {sim.model().controller}, true, m.partial);
    write_string_attribute(f, "flocksim_version", {flocksim_version()}, true, m.partial);
    write_number_attribute(f, "dt", H5T_NATIVE_DOUBLE, sim.model().dt, m.partial);
    write_number_attribute(f, "n_robots", H5T_NATIVE_INT64, static_cast<std::int64_t>(n), m.partial);
    write_number_attribute(f, "log_every", H5T_NATIVE_INT64, static_cast<std::int64_t>(log_every()), m.partial);
    // float32 keeps ~7 digits: 4 µm at 30 m, plenty for a figure or a replay, not a restart.
    write_string_attribute(f, "precision", {m.options.float64 ? "float64" : "float32"}, true, m.partial);
    const hid_t real = m.options.float64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE;
    m.step.mem_type = H5T_NATIVE_INT64;
    m.create(m.step, "step", H5T_STD_I64LE, {});
    m.create(m.time, "time", H5T_IEEE_F64LE, {});
    m.create(m.position, "position", real, {n, 3});
    m.create(m.velocity, "velocity", real, {n, 3});
    m.create(m.heading, "heading", real, {n});
    m.create(m.clearance, "clearance", real, {n});
    // A zero-sized chunk is not allowed: a controller without status columns has no `status`.
    if (c > 0) {
      m.create(m.status, "status", real, {n, c});
      write_string_attribute(m.status.dataset.get(), "columns", sim.status_columns(), false, m.partial);
    }
    // Whether each robot is the leader does not change over a run: one value per robot.
    std::vector<std::uint8_t> leader(n);
    for (std::size_t i = 0; i < n; ++i) leader[i] = robots[i].leader ? 1 : 0;
    const hsize_t dims = n;
    Id space(H5Screate_simple(1, &dims, nullptr), H5Sclose);
    Id d(H5Dcreate2(f, "leader", H5T_STD_U8LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (!d.valid() || (n > 0 && H5Dwrite(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, leader.data()) < 0))
      fail(m.partial, "writing leader");
  }
}

void Hdf5TrajectoryWriter::write_step(const Simulation& sim) {
  Impl& m = *impl_;
  start(sim);
  const auto& robots = sim.model().robots;
  const std::size_t n = sim.positions().size();
  const std::size_t c = sim.status_columns().size();
  const auto& world = sim.model().world;
  m.step.buffer.push_back(sim.step_index());
  m.time.buffer.push_back(sim.time());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = sim.positions()[i];
    const Vec3& v = sim.velocities()[i];
    m.position.buffer.insert(m.position.buffer.end(), {p.x(), p.y(), p.z()});
    m.velocity.buffer.insert(m.velocity.buffer.end(), {v.x(), v.y(), v.z()});
    m.heading.buffer.push_back(sim.headings()[i]);
    // As in the CSV: without any obstacle clearance is unbounded, stored as NaN.
    const double clearance = world.clearance(p) - robots[i].body_radius;
    m.clearance.buffer.push_back(std::isfinite(clearance) ? clearance : std::nan(""));
    if (c > 0) {
      const auto s = sim.status(static_cast<int>(i));
      m.status.buffer.insert(m.status.buffer.end(), s.begin(), s.end());
    }
  }
  if (++m.buffered == m.block) m.flush();
}

void Hdf5TrajectoryWriter::commit() {
  Impl& m = *impl_;
  if (!m.file.valid()) return;
  m.flush();
  m.close_all();
  if (m.file.reset() < 0) throw std::runtime_error("error closing " + m.partial);
  // The record describes the closed file's bytes, which the renames keep; an
  // h5 left without its record by a crash between them is refused as such.
  write_checksum_record(m.partial, std::filesystem::path(m.path).filename().string(), m.record + ".partial");
  std::filesystem::rename(m.partial, m.path);
  std::filesystem::rename(m.record + ".partial", m.record);
}

std::string hdf5_checksum_path(const std::string& h5_path) { return h5_path + ".sum"; }

}  // namespace flocksim
