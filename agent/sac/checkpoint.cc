#include "agent/sac/checkpoint.h"

#include <cstring>

#include "common/atomic_file.h"
#include "common/error.h"

namespace brhpo {

namespace {

constexpr size_t kHeaderBytes = 8 + 4 + 4 + 8;
constexpr size_t kChecksumBytes = 8;

template <typename T>
void Append(std::string* out, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));  // the project targets little-endian machines
  out->append(buf, sizeof(T));
}

template <typename T>
T ReadAt(const std::string& s, size_t pos) {
  T v;
  std::memcpy(&v, s.data() + pos, sizeof(T));
  return v;
}

[[noreturn]] void FileError(const std::string& path, const std::string& message,
                            const std::string& section = "") {
  throw Error(Location{path, 0, 0, section}, message);
}

}  // namespace

uint64_t Fnv1a64(const void* data, size_t n, uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  uint64_t h = seed;
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

void Checkpoint::Put(const std::string& name, std::string bytes) {
  sections_[name] = std::move(bytes);
}

bool Checkpoint::Has(const std::string& name) const { return sections_.count(name) != 0; }

const std::string& Checkpoint::Get(const std::string& name) const {
  auto it = sections_.find(name);
  if (it == sections_.end()) FileError(path_, "missing section", name);
  return it->second;
}

std::vector<std::string> Checkpoint::SectionNames() const {
  std::vector<std::string> names;
  for (const auto& [name, bytes] : sections_) names.push_back(name);
  return names;
}

void Checkpoint::Save(const std::string& path) const {
  std::string payload;
  for (const auto& [name, bytes] : sections_) {
    Append<uint32_t>(&payload, static_cast<uint32_t>(name.size()));
    payload += name;
    Append<uint64_t>(&payload, bytes.size());
    payload += bytes;
  }
  std::string file(kMagic, 8);
  Append<uint32_t>(&file, kVersion);
  Append<uint32_t>(&file, static_cast<uint32_t>(sections_.size()));
  Append<uint64_t>(&file, payload.size());
  file += payload;
  Append<uint64_t>(&file, Fnv1a64(file.data(), file.size()));
  WriteFileAtomically(path, file);
}

Checkpoint Checkpoint::Load(const std::string& path) {
  const std::string file = ReadWholeFile(path);
  // Header: magic, version, section count, payload size.
  if (file.size() < kHeaderBytes) {
    FileError(path, "truncated file: " + std::to_string(file.size()) + " bytes, shorter than the " +
                        std::to_string(kHeaderBytes) + "-byte header");
  }
  if (std::memcmp(file.data(), kMagic, 8) != 0) {
    FileError(path, "not a brhpo checkpoint (bad magic)");
  }
  const auto version = ReadAt<uint32_t>(file, 8);
  if (version != kVersion) {
    FileError(path, "unsupported checkpoint version " + std::to_string(version) +
                        " (this build reads version " + std::to_string(kVersion) + ")");
  }
  const auto count = ReadAt<uint32_t>(file, 12);
  const auto payload = ReadAt<uint64_t>(file, 16);
  const uint64_t available = file.size() - kHeaderBytes;
  if (available < kChecksumBytes || payload > available - kChecksumBytes) {
    FileError(path,
              "truncated file: header says " + std::to_string(payload) +
                  " payload bytes, file holds " +
                  std::to_string(available < kChecksumBytes ? 0 : available - kChecksumBytes));
  }
  if (payload < available - kChecksumBytes) {
    FileError(path, "file has " + std::to_string(available - kChecksumBytes - payload) +
                        " unexpected trailing bytes");
  }
  // Checksum over everything before it.
  const size_t body = kHeaderBytes + payload;
  if (ReadAt<uint64_t>(file, body) != Fnv1a64(file.data(), body)) {
    FileError(path, "checksum mismatch (file is corrupted)");
  }
  // Sections.
  Checkpoint ckpt;
  size_t pos = kHeaderBytes;
  for (uint32_t i = 0; i < count; ++i) {
    if (body - pos < 4) FileError(path, "section table runs past the payload");
    const auto name_len = ReadAt<uint32_t>(file, pos);
    pos += 4;
    if (body - pos < name_len + 8ULL) FileError(path, "section table runs past the payload");
    std::string name = file.substr(pos, name_len);
    pos += name_len;
    const auto len = ReadAt<uint64_t>(file, pos);
    pos += 8;
    if (body - pos < len) FileError(path, "section data runs past the payload", name);
    if (ckpt.sections_.count(name) != 0) FileError(path, "duplicate section", name);
    ckpt.sections_[name] = file.substr(pos, len);
    pos += len;
  }
  if (pos != body) FileError(path, "payload has bytes after the last section");
  ckpt.path_ = path;
  return ckpt;
}

// ---- SectionWriter ------------------------------------------------------------------------

void SectionWriter::U32(uint32_t v) { Append(&bytes_, v); }
void SectionWriter::U64(uint64_t v) { Append(&bytes_, v); }
void SectionWriter::I64(int64_t v) { Append(&bytes_, v); }
void SectionWriter::F32(float v) { Append(&bytes_, v); }
void SectionWriter::F64(double v) { Append(&bytes_, v); }
void SectionWriter::String(const std::string& s) {
  U64(s.size());
  bytes_ += s;
}
void SectionWriter::Floats(const float* data, int64_t n) {
  bytes_.append(reinterpret_cast<const char*>(data), static_cast<size_t>(n) * sizeof(float));
}
void SectionWriter::Matrix(const Eigen::MatrixXf& m) {
  U64(m.rows());
  U64(m.cols());
  Floats(m.data(), m.size());
}
void SectionWriter::RowVector(const Eigen::RowVectorXf& v) {
  U64(v.size());
  Floats(v.data(), v.size());
}
void SectionWriter::Vector(const Eigen::VectorXf& v) {
  U64(v.size());
  Floats(v.data(), v.size());
}

// ---- SectionReader ------------------------------------------------------------------------

SectionReader::SectionReader(const Checkpoint& checkpoint, const std::string& section)
    : file_(checkpoint.path()), section_(section), bytes_(&checkpoint.Get(section)) {}

void SectionReader::Fail(const std::string& message) const {
  throw Error(Location{file_, 0, 0, section_}, message);
}

const char* SectionReader::Take(size_t n, const char* what) {
  if (remaining() < n) {
    Fail(std::string("section too short: ") + what + " needs " + std::to_string(n) +
         " bytes at offset " + std::to_string(pos_) + ", " + std::to_string(remaining()) + " left");
  }
  const char* p = bytes_->data() + pos_;
  pos_ += n;
  return p;
}

uint32_t SectionReader::U32() {
  uint32_t v;
  std::memcpy(&v, Take(4, "u32"), 4);
  return v;
}
uint64_t SectionReader::U64() {
  uint64_t v;
  std::memcpy(&v, Take(8, "u64"), 8);
  return v;
}
int64_t SectionReader::I64() {
  int64_t v;
  std::memcpy(&v, Take(8, "i64"), 8);
  return v;
}
float SectionReader::F32() {
  float v;
  std::memcpy(&v, Take(4, "f32"), 4);
  return v;
}
double SectionReader::F64() {
  double v;
  std::memcpy(&v, Take(8, "f64"), 8);
  return v;
}
std::string SectionReader::String() {
  const uint64_t n = U64();
  if (n > remaining()) Fail("string length " + std::to_string(n) + " runs past the section");
  return std::string(Take(n, "string"), n);
}
void SectionReader::Floats(float* data, int64_t n) {
  const size_t bytes = static_cast<size_t>(n) * sizeof(float);
  const char* from = Take(bytes, "float array");
  if (bytes > 0) std::memcpy(data, from, bytes);  // an empty array may have no storage at all
}
void SectionReader::MatrixInto(Eigen::MatrixXf* m, int64_t rows, int64_t cols,
                               const std::string& what) {
  const uint64_t r = U64(), c = U64();
  if (static_cast<int64_t>(r) != rows || static_cast<int64_t>(c) != cols) {
    Fail(what + " is " + std::to_string(r) + " x " + std::to_string(c) + " in the file, expected " +
         std::to_string(rows) + " x " + std::to_string(cols));
  }
  m->resize(rows, cols);
  Floats(m->data(), rows * cols);
}
void SectionReader::RowVectorInto(Eigen::RowVectorXf* v, int64_t n, const std::string& what) {
  const uint64_t len = U64();
  if (static_cast<int64_t>(len) != n) {
    Fail(what + " has " + std::to_string(len) + " entries in the file, expected " +
         std::to_string(n));
  }
  v->resize(n);
  Floats(v->data(), n);
}
void SectionReader::VectorInto(Eigen::VectorXf* v, int64_t n, const std::string& what) {
  const uint64_t len = U64();
  if (static_cast<int64_t>(len) != n) {
    Fail(what + " has " + std::to_string(len) + " entries in the file, expected " +
         std::to_string(n));
  }
  v->resize(n);
  Floats(v->data(), n);
}
void SectionReader::Finish() const {
  if (remaining() != 0) {
    Fail(std::to_string(remaining()) + " unexpected bytes at the end of the section");
  }
}

}  // namespace brhpo
