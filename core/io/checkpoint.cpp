// SPDX-License-Identifier: Apache-2.0
// The checkpoint file format (docs/checkpoints.md) and the one place the
// solver state is serialised (write_state / read_state).
#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <utility>

#include "solver/simulation.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'L', 'D', 'E', 'M', 'C', 'K', 'P', 'T'};
constexpr std::size_t kBufferBytes = std::size_t{1} << 16;
constexpr std::size_t kHashChunkBytes = std::size_t{1} << 20;
constexpr const char* kCorrupt = "CHECKPOINT_CORRUPT";

// Header layout: magic[8], u32 version, u32 header bytes, u64 body bytes,
// SHA-256 of the body [32], u64 reserved (0).
struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t header_bytes;
  std::uint64_t body_bytes;
  std::uint8_t body_sha256[32];
  std::uint64_t reserved;
};
static_assert(sizeof(Header) == CheckpointWriter::kHeaderBytes, "the header is 64 bytes on disk");
static_assert(std::is_trivially_copyable_v<Header>);

std::size_t element_bytes(CheckpointType type) {
  switch (type) {
    case CheckpointType::kF64:
    case CheckpointType::kU64:
    case CheckpointType::kI64:
      return 8;
    case CheckpointType::kF32:
    case CheckpointType::kU32:
    case CheckpointType::kI32:
      return 4;
    case CheckpointType::kU16:
      return 2;
    case CheckpointType::kU8:
      return 1;
  }
  return 0;  // an unknown code read from a file
}

const char* type_name(CheckpointType type) {
  switch (type) {
    case CheckpointType::kF64:
      return "f64";
    case CheckpointType::kF32:
      return "f32";
    case CheckpointType::kU8:
      return "u8";
    case CheckpointType::kU16:
      return "u16";
    case CheckpointType::kU32:
      return "u32";
    case CheckpointType::kU64:
      return "u64";
    case CheckpointType::kI32:
      return "i32";
    case CheckpointType::kI64:
      return "i64";
  }
  return "unknown";
}

std::string os_reason(int error) { return std::generic_category().message(error); }

fs::path directory_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

/// Reads exactly `bytes` at `offset`; false on an I/O error or end of file.
bool read_at(int fd, void* into, std::size_t bytes, std::uint64_t offset, int& error) {
  auto* out = static_cast<std::uint8_t*>(into);
  while (bytes > 0) {
    const ssize_t got = ::pread(fd, out, bytes, off_t(offset));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      error = got < 0 ? errno : 0;
      return false;
    }
    out += got;
    bytes -= std::size_t(got);
    offset += std::uint64_t(got);
  }
  return true;
}

Status corrupt(const fs::path& path, const std::string& what) {
  return Status(StatusCode::kDataLoss, "checkpoint " + path.string() + ": " + what, kCorrupt);
}

}  // namespace

// --- CheckpointWriter --------------------------------------------------------

Result<CheckpointWriter> CheckpointWriter::create(const fs::path& path) {
  fs::path partial = path;
  partial += ".partial";
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    return Status(StatusCode::kUnavailable, "checkpoint " + path.string() + ": cannot create " +
                                                partial.string() + ": " + os_reason(errno));
  }
  CheckpointWriter writer(path, std::move(partial), fd);
  // The header is written last, once the body's length and checksum are known.
  const Header placeholder{};
  writer.append(&placeholder, sizeof placeholder);
  writer.body_bytes_ = 0;
  writer.body_hash_ = Sha256();
  return writer;
}

CheckpointWriter::CheckpointWriter(fs::path path, fs::path partial, int fd)
    : path_(std::move(path)), partial_(std::move(partial)), fd_(fd) {
  buffer_.reserve(kBufferBytes);
}

CheckpointWriter::CheckpointWriter(CheckpointWriter&& other) noexcept
    : path_(std::move(other.path_)),
      partial_(std::move(other.partial_)),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)),
      body_bytes_(other.body_bytes_),
      body_hash_(std::move(other.body_hash_)),
      error_(std::move(other.error_)),
      finished_(std::exchange(other.finished_, true)) {}

CheckpointWriter::~CheckpointWriter() {
  if (!finished_) discard();
}

void CheckpointWriter::discard() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  std::error_code ec;
  fs::remove(partial_, ec);
}

void CheckpointWriter::fail(const std::string& what, int error) {
  if (!error_.ok()) return;
  error_ = Status(StatusCode::kUnavailable,
                  "checkpoint " + path_.string() + ": " + what + ": " + os_reason(error));
}

void CheckpointWriter::flush_buffer() {
  const std::uint8_t* data = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0 && error_.ok()) {
    const ssize_t put = ::write(fd_, data, left);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0) {
      fail("cannot write " + partial_.string(), errno);
      break;
    }
    data += put;
    left -= std::size_t(put);
  }
  buffer_.clear();
}

void CheckpointWriter::append(const void* data, std::size_t bytes) {
  if (!error_.ok() || bytes == 0) return;
  body_hash_.update(data, bytes);
  body_bytes_ += bytes;
  const auto* in = static_cast<const std::uint8_t*>(data);
  if (buffer_.size() + bytes <= kBufferBytes) {
    buffer_.insert(buffer_.end(), in, in + bytes);
    return;
  }
  flush_buffer();
  if (bytes <= kBufferBytes) {
    buffer_.insert(buffer_.end(), in, in + bytes);
    return;
  }
  // Large arrays go straight from the caller's memory.
  while (bytes > 0 && error_.ok()) {
    const ssize_t put = ::write(fd_, in, bytes);
    if (put < 0 && errno == EINTR) continue;
    if (put < 0) {
      fail("cannot write " + partial_.string(), errno);
      break;
    }
    in += put;
    bytes -= std::size_t(put);
  }
}

// Record layout: u16 name length, name, u8 type, u64 count, count elements.
void CheckpointWriter::put_raw(std::string_view name, CheckpointType type, std::uint64_t count,
                               const void* data, std::size_t bytes) {
  if (finished_) {
    if (error_.ok()) {
      error_ = Status(StatusCode::kFailedPrecondition,
                      "checkpoint " + path_.string() + ": put after finish()");
    }
    return;
  }
  const auto name_length = std::uint16_t(std::min<std::size_t>(name.size(), 0xFFFF));
  const auto type_code = static_cast<std::uint8_t>(type);
  append(&name_length, sizeof name_length);
  append(name.data(), name_length);
  append(&type_code, sizeof type_code);
  append(&count, sizeof count);
  append(data, bytes);
}

void CheckpointWriter::put_string(std::string_view name, std::string_view text) {
  put(name, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()),
                                          text.size()));
}

Status CheckpointWriter::finish() {
  if (finished_) {
    return error_.ok() ? Status(StatusCode::kFailedPrecondition,
                                "checkpoint " + path_.string() + ": finish() called twice")
                       : error_;
  }
  flush_buffer();
  if (error_.ok()) {
    Header header{};
    std::memcpy(header.magic, kMagic, sizeof kMagic);
    header.version = kCheckpointFormatVersion;
    header.header_bytes = kHeaderBytes;
    header.body_bytes = body_bytes_;
    const Sha256Digest digest = body_hash_.finish();
    std::memcpy(header.body_sha256, digest.data(), digest.size());
    if (::pwrite(fd_, &header, sizeof header, 0) != ssize_t(sizeof header)) {
      fail("cannot write the header of " + partial_.string(), errno);
    }
  }
  if (error_.ok() && ::fsync(fd_) != 0) fail("cannot fsync " + partial_.string(), errno);
  if (error_.ok()) {
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) fail("cannot close " + partial_.string(), errno);
  }
  if (error_.ok() && ::rename(partial_.c_str(), path_.c_str()) != 0) {
    fail("cannot rename " + partial_.string() + " to " + path_.filename().string(), errno);
  }
  if (!error_.ok()) {
    discard();
    finished_ = true;
    return error_;
  }
  finished_ = true;
  // The rename is durable only once the directory is.
  const fs::path directory = directory_of(path_);
  const int dir_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0 || ::fsync(dir_fd) != 0) {
    fail("cannot fsync directory " + directory.string(), errno);
  }
  if (dir_fd >= 0) ::close(dir_fd);
  return error_;
}

// --- CheckpointReader --------------------------------------------------------

Result<CheckpointReader> CheckpointReader::open(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) {
      return Status(StatusCode::kNotFound, "checkpoint " + path.string() + " does not exist");
    }
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be opened: " + os_reason(error));
  }
  CheckpointReader reader(path, fd);
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be read: " + os_reason(errno));
  }
  if (!S_ISREG(info.st_mode)) {
    return Status(StatusCode::kUnavailable, "checkpoint " + path.string() + " is not a file");
  }
  const auto file_bytes = std::uint64_t(info.st_size);
  Header header{};
  int error = 0;
  if (file_bytes < sizeof header) {
    return corrupt(path, "truncated: " + std::to_string(file_bytes) + " bytes, less than the " +
                             std::to_string(sizeof header) + "-byte header");
  }
  if (!read_at(fd, &header, sizeof header, 0, error)) {
    return Status(StatusCode::kUnavailable,
                  "checkpoint " + path.string() + " cannot be read: " + os_reason(error));
  }
  if (std::memcmp(header.magic, kMagic, sizeof kMagic) != 0) {
    return corrupt(path, "not an ldem checkpoint (no LDEMCKPT magic)");
  }
  if (header.version != kCheckpointFormatVersion) {
    return Status(StatusCode::kFailedPrecondition,
                  "checkpoint " + path.string() + " has format version " +
                      std::to_string(header.version) + "; this build reads version " +
                      std::to_string(kCheckpointFormatVersion),
                  "CHECKPOINT_VERSION");
  }
  if (header.header_bytes != sizeof header) {
    return corrupt(path, "header size " + std::to_string(header.header_bytes) + ", expected " +
                             std::to_string(sizeof header));
  }
  const std::uint64_t expected_bytes = sizeof header + header.body_bytes;
  if (file_bytes != expected_bytes) {
    return corrupt(path, (file_bytes < expected_bytes ? "truncated: " : "trailing bytes: ") +
                             std::to_string(file_bytes) + " bytes, the header says " +
                             std::to_string(expected_bytes));
  }

  // The checksum first: nothing of a damaged body is interpreted.
  {
    Sha256 hash;
    std::vector<std::uint8_t> chunk(std::min<std::uint64_t>(kHashChunkBytes, header.body_bytes));
    for (std::uint64_t done = 0; done < header.body_bytes;) {
      const std::size_t n =
          std::size_t(std::min<std::uint64_t>(chunk.size(), header.body_bytes - done));
      if (!read_at(fd, chunk.data(), n, sizeof header + done, error)) {
        return Status(StatusCode::kUnavailable,
                      "checkpoint " + path.string() + " cannot be read: " + os_reason(error));
      }
      hash.update(chunk.data(), n);
      done += n;
    }
    const Sha256Digest digest = hash.finish();
    if (std::memcmp(digest.data(), header.body_sha256, digest.size()) != 0) {
      Sha256Digest stored;
      std::memcpy(stored.data(), header.body_sha256, stored.size());
      return corrupt(
          path, "the body's SHA-256 is " + to_hex(digest) + ", the header says " + to_hex(stored));
    }
  }

  // Index the records.
  std::uint64_t at = sizeof header;
  while (at < expected_bytes) {
    std::uint16_t name_length = 0;
    std::uint8_t type_code = 0;
    std::uint64_t count = 0;
    std::string name;
    bool ok = expected_bytes - at >= sizeof name_length &&
              read_at(fd, &name_length, sizeof name_length, at, error);
    at += sizeof name_length;
    if (ok) {
      ok = expected_bytes - at >= name_length + sizeof type_code + sizeof count;
      name.resize(name_length);
    }
    ok = ok && read_at(fd, name.data(), name_length, at, error) &&
         read_at(fd, &type_code, sizeof type_code, at + name_length, error) &&
         read_at(fd, &count, sizeof count, at + name_length + sizeof type_code, error);
    if (!ok) return corrupt(path, "a record header runs past the end of the file");
    at += name_length + sizeof type_code + sizeof count;
    const auto type = static_cast<CheckpointType>(type_code);
    const std::size_t size = element_bytes(type);
    if (size == 0) {
      return corrupt(path,
                     "record '" + name + "' has unknown type code " + std::to_string(type_code));
    }
    if (count > (expected_bytes - at) / size) {
      return corrupt(path, "record '" + name + "' runs past the end of the file");
    }
    if (!reader.index_.emplace(name, Entry{type, count, at}).second) {
      return corrupt(path, "record '" + name + "' appears twice");
    }
    at += count * size;
  }
  return reader;
}

CheckpointReader::CheckpointReader(fs::path path, int fd) : path_(std::move(path)), fd_(fd) {}

CheckpointReader::CheckpointReader(CheckpointReader&& other) noexcept
    : path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      index_(std::move(other.index_)),
      error_(std::move(other.error_)) {}

CheckpointReader::~CheckpointReader() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointReader::fail(Status status) {
  if (error_.ok()) error_ = std::move(status);
}

const CheckpointReader::Entry* CheckpointReader::find(std::string_view name, CheckpointType type) {
  if (!error_.ok()) return nullptr;
  const auto it = index_.find(name);
  if (it == index_.end()) {
    fail(corrupt(path_, "has no '" + std::string(name) + "'"));
    return nullptr;
  }
  if (it->second.type != type) {
    fail(corrupt(path_, "'" + std::string(name) + "' holds " + type_name(it->second.type) +
                            ", expected " + type_name(type)));
    return nullptr;
  }
  return &it->second;
}

std::size_t CheckpointReader::stored_count(std::string_view name, CheckpointType type,
                                           std::size_t row) {
  const Entry* entry = find(name, type);
  if (entry == nullptr) return 0;
  if (entry->count % row != 0) {
    fail(corrupt(path_, "'" + std::string(name) + "' has " + std::to_string(entry->count) +
                            " values, not a multiple of " + std::to_string(row)));
    return 0;
  }
  return std::size_t(entry->count);
}

void CheckpointReader::read_raw(std::string_view name, CheckpointType type, std::uint64_t count,
                                void* into, std::size_t bytes) {
  const Entry* entry = find(name, type);
  if (entry == nullptr) return;
  if (entry->count != count) {
    fail(corrupt(path_, "'" + std::string(name) + "' has " + std::to_string(entry->count) +
                            " values, expected " + std::to_string(count)));
    return;
  }
  int error = 0;
  if (bytes > 0 && !read_at(fd_, into, bytes, entry->offset, error)) {
    fail(Status(StatusCode::kUnavailable,
                "checkpoint " + path_.string() + " cannot be read: " + os_reason(error)));
  }
}

std::string CheckpointReader::read_string(std::string_view name) {
  std::vector<std::uint8_t> bytes;
  read(name, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// --- Identity -----------------------------------------------------------------

CheckpointIdentity CheckpointIdentity::of(const Model& model) {
  CheckpointIdentity id;
  id.scenario_name = model.name;
  id.scenario_sha256 = to_hex(sha256(model.scenario_text));
  id.cells = {model.domain.nx, model.domain.ny, model.domain.nz};
  const LatticeGrid grid(model.domain.nx, model.domain.ny, model.domain.nz);
  id.corner_slots = grid.corner_slots();
  id.centre_slots = grid.centre_slots();
  id.dt = model.report.dt;
  id.steps = model.report.steps;
  id.software_version = LDEM_VERSION;
  return id;
}

void write_identity(CheckpointWriter& out, const CheckpointIdentity& id) {
  out.put_string("identity/scenario_name", id.scenario_name);
  out.put_string("identity/scenario_sha256", id.scenario_sha256);
  out.put("identity/cells", std::span<const std::uint32_t>(id.cells));
  out.put_scalar("identity/corner_slots", id.corner_slots);
  out.put_scalar("identity/centre_slots", id.centre_slots);
  out.put_scalar("identity/dt", id.dt);
  out.put_scalar("identity/steps", id.steps);
  out.put_string("identity/software_version", id.software_version);
}

Status check_identity(CheckpointReader& in, const CheckpointIdentity& expected) {
  CheckpointIdentity stored;
  stored.scenario_name = in.read_string("identity/scenario_name");
  stored.scenario_sha256 = in.read_string("identity/scenario_sha256");
  in.read("identity/cells", std::span<std::uint32_t>(stored.cells));
  stored.corner_slots = in.read_scalar<std::uint64_t>("identity/corner_slots");
  stored.centre_slots = in.read_scalar<std::uint64_t>("identity/centre_slots");
  stored.dt = in.read_scalar<double>("identity/dt");
  stored.steps = in.read_scalar<std::uint64_t>("identity/steps");
  stored.software_version = in.read_string("identity/software_version");
  if (!in.status().ok()) return in.status();

  auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    return Status(StatusCode::kFailedPrecondition,
                  "checkpoint " + in.path().string() + " is of another run: " + what + " is " +
                      theirs + " in the checkpoint and " + ours + " in this run",
                  "CHECKPOINT_MISMATCH");
  };
  auto cells = [](const std::array<std::uint32_t, 3>& c) {
    return std::to_string(c[0]) + " x " + std::to_string(c[1]) + " x " + std::to_string(c[2]);
  };
  auto number = [](double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return std::string(text);
  };
  if (stored.scenario_name != expected.scenario_name) {
    return mismatch("the scenario name", "'" + stored.scenario_name + "'",
                    "'" + expected.scenario_name + "'");
  }
  if (stored.cells != expected.cells) {
    return mismatch("the lattice", cells(stored.cells) + " cells",
                    cells(expected.cells) + " cells");
  }
  if (stored.corner_slots != expected.corner_slots ||
      stored.centre_slots != expected.centre_slots) {
    return mismatch(
        "the slot count (corners, centres)",
        std::to_string(stored.corner_slots) + ", " + std::to_string(stored.centre_slots),
        std::to_string(expected.corner_slots) + ", " + std::to_string(expected.centre_slots));
  }
  if (stored.scenario_sha256 != expected.scenario_sha256) {
    return mismatch("the scenario text's SHA-256 (the scenario was changed)",
                    stored.scenario_sha256, expected.scenario_sha256);
  }
  if (stored.dt != expected.dt) {
    return mismatch("the time step dt (s)", number(stored.dt), number(expected.dt));
  }
  if (stored.steps != expected.steps) {
    return mismatch("the step count", std::to_string(stored.steps), std::to_string(expected.steps));
  }
  if (stored.software_version != expected.software_version) {
    return mismatch("the ldem version", stored.software_version, expected.software_version);
  }
  return {};
}

// --- Solver state ---------------------------------------------------------------

// u_next is not stored: between steps it is scratch that compute_step()
// rewrites at every node before anything reads it, and its ghost slots, like
// u's, are zero. Arrays are stored whole, ghost slots included.
void write_state(CheckpointWriter& out, const Simulation& sim) {
  const State& s = sim.state();
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    out.put(std::string("state/corners/u_") + kAxes[a], s.corners.u[a]);
    out.put(std::string("state/corners/v_") + kAxes[a], s.corners.v[a]);
    out.put(std::string("state/centres/u_") + kAxes[a], s.centres.u[a]);
    out.put(std::string("state/centres/v_") + kAxes[a], s.centres.v[a]);
  }
  for (int f = 0; f < kBarFamilyCount; ++f) {
    out.put("state/damage/max_strain_" + std::to_string(f), s.damage.max_strain[f]);
    out.put("state/damage/tension_ratio_" + std::to_string(f), s.damage.tension_ratio[f]);
  }
  std::vector<std::uint8_t> break_family;
  std::vector<std::uint32_t> break_slot;
  std::vector<std::uint64_t> break_step;
  for (const BarBreak& b : s.damage.breaks) {
    break_family.push_back(b.family);
    break_slot.push_back(b.slot);
    break_step.push_back(b.step);
  }
  out.put("state/damage/break_family", break_family);
  out.put("state/damage/break_slot", break_slot);
  out.put("state/damage/break_step", break_step);
  out.put_scalar("state/step", s.step);
  const EnergyLedger& l = sim.ledger();
  out.put_scalar("ledger/external_work", l.external_work);
  out.put_scalar("ledger/damping", l.damping);
  out.put_scalar("ledger/absorbed", l.absorbed);
  out.put_scalar("ledger/fracture", l.fracture);
}

void read_state(CheckpointReader& in, Simulation& sim) {
  const LatticeGrid& g = sim.lattice().grid;
  State s;
  s.corners.resize(g.corner_slots());
  s.centres.resize(g.centre_slots());
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    in.read(std::string("state/corners/u_") + kAxes[a], std::span<double>(s.corners.u[a]));
    in.read(std::string("state/corners/v_") + kAxes[a], std::span<double>(s.corners.v[a]));
    in.read(std::string("state/centres/u_") + kAxes[a], std::span<double>(s.centres.u[a]));
    in.read(std::string("state/centres/v_") + kAxes[a], std::span<double>(s.centres.v[a]));
  }
  // Damage arrays are empty unless the model has damage; create() sized them.
  const BarDamageState& sized = sim.state().damage;
  for (int f = 0; f < kBarFamilyCount; ++f) {
    s.damage.max_strain[f].resize(sized.max_strain[f].size());
    s.damage.tension_ratio[f].resize(sized.tension_ratio[f].size());
    in.read("state/damage/max_strain_" + std::to_string(f),
            std::span<float>(s.damage.max_strain[f]));
    in.read("state/damage/tension_ratio_" + std::to_string(f),
            std::span<float>(s.damage.tension_ratio[f]));
  }
  std::vector<std::uint8_t> break_family;
  std::vector<std::uint32_t> break_slot;
  std::vector<std::uint64_t> break_step;
  in.read("state/damage/break_family", break_family);
  in.read("state/damage/break_slot", break_slot);
  in.read("state/damage/break_step", break_step);
  if (in.status().ok() &&
      (break_slot.size() != break_family.size() || break_step.size() != break_family.size())) {
    in.fail(corrupt(in.path(), "the break lists have different lengths"));
  }
  for (std::size_t i = 0; in.status().ok() && i < break_family.size(); ++i) {
    s.damage.breaks.push_back({break_family[i], break_slot[i], break_step[i]});
  }
  s.step = in.read_scalar<std::uint64_t>("state/step");
  EnergyLedger l;
  l.external_work = in.read_scalar<double>("ledger/external_work");
  l.damping = in.read_scalar<double>("ledger/damping");
  l.absorbed = in.read_scalar<double>("ledger/absorbed");
  l.fracture = in.read_scalar<double>("ledger/fracture");
  if (!in.status().ok()) return;
  if (s.step > sim.model().report.steps) {
    in.fail(corrupt(in.path(), "step " + std::to_string(s.step) + " is past the run's last step " +
                                   std::to_string(sim.model().report.steps)));
    return;
  }
  sim.set_state(std::move(s));
  sim.set_ledger(l);
}

// --- Snapshots ------------------------------------------------------------------

void write_snapshot(CheckpointWriter& out, std::size_t index, const Snapshot& snapshot) {
  const std::string prefix = "snapshots/" + std::to_string(index) + "/";
  out.put_scalar(prefix + "time", snapshot.time);
  out.put_scalar(prefix + "step", snapshot.step);
  out.put(prefix + "corner_displacement", snapshot.corner_displacement);
  out.put(prefix + "corner_velocity", snapshot.corner_velocity);
  out.put(prefix + "centre_displacement", snapshot.centre_displacement);
  out.put(prefix + "centre_velocity", snapshot.centre_velocity);
}

Snapshot read_snapshot(CheckpointReader& in, std::size_t index) {
  const std::string prefix = "snapshots/" + std::to_string(index) + "/";
  Snapshot snapshot;
  snapshot.time = in.read_scalar<double>(prefix + "time");
  snapshot.step = in.read_scalar<std::uint64_t>(prefix + "step");
  in.read(prefix + "corner_displacement", snapshot.corner_displacement);
  in.read(prefix + "corner_velocity", snapshot.corner_velocity);
  in.read(prefix + "centre_displacement", snapshot.centre_displacement);
  in.read(prefix + "centre_velocity", snapshot.centre_velocity);
  return snapshot;
}

}  // namespace ldem
