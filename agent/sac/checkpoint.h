// Checkpoints: a versioned binary container of named sections, written atomically and read
// back only when the whole file is intact.
//
// File format (all integers little-endian):
//   magic        8 bytes  "BRHPOCKP"
//   version      u32      Checkpoint::kVersion
//   sections     u32      number of sections
//   payload      u64      bytes of the section records that follow
//   per section: u32 name length, name bytes (UTF-8, unique), u64 data length, data bytes
//   checksum     u64      FNV-1a 64 of every byte before it (header and sections)
//
// A Checkpoint is an in-memory map name -> bytes. Modules serialize themselves into sections
// (Sac into "<prefix>/..." sections, ReplayBuffer into "<prefix>", the trainer into its own:
// RNG states, counters); SectionWriter / SectionReader give typed binary fields.
//
// Save() writes "<path>.tmp.<pid>", fsyncs it and renames it over path (WriteFileAtomically), so a
// killed process leaves either the old file or the new one, never a half-written one.
// Load() reads the whole file and checks magic, version, sizes and checksum before it returns
// anything; on any problem it throws brhpo::Error whose location names the file (and the
// section, where one is at fault) and whose message says what is wrong, e.g.
//   run/ckpt.bin: error: truncated file: header says 4096 payload bytes, file holds 1200
//   run/ckpt.bin: error: checksum mismatch (file is corrupted)
//   run/ckpt.bin: error: sac/config: obs_dim is 29 in the file, 30 in this agent
// Consumers (Sac::Load, ReplayBuffer::Load) validate every section they need against their own
// sizes before they change any state, so a mismatched file never loads half-way.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace brhpo {

class Checkpoint {
 public:
  static constexpr uint32_t kVersion = 1;
  static constexpr char kMagic[9] = "BRHPOCKP";

  // Adds or replaces a section.
  void Put(const std::string& name, std::string bytes);
  bool Has(const std::string& name) const;
  // The bytes of a section; throws brhpo::Error "missing section" (naming file and section).
  const std::string& Get(const std::string& name) const;
  // Section names in sorted order.
  std::vector<std::string> SectionNames() const;

  // Writes the file atomically (see above). Throws brhpo::Error naming the path on I/O failure.
  void Save(const std::string& path) const;
  // Reads and fully validates a file. Throws brhpo::Error naming the path and the problem.
  static Checkpoint Load(const std::string& path);

  // The file this checkpoint was loaded from (empty for one built in memory); used in messages.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, std::string> sections_;
};

// Appends typed fields to a byte string (little-endian, floats as IEEE bits).
class SectionWriter {
 public:
  void U32(uint32_t v);
  void U64(uint64_t v);
  void I64(int64_t v);
  void F32(float v);
  void F64(double v);
  void String(const std::string& s);            // u64 length + bytes
  void Floats(const float* data, int64_t n);    // n raw floats, no length
  void Matrix(const Eigen::MatrixXf& m);        // u64 rows, u64 cols, column-major data
  void RowVector(const Eigen::RowVectorXf& v);  // u64 length + data
  void Vector(const Eigen::VectorXf& v);        // u64 length + data
  // The bytes written so far (moves them out).
  std::string Take() { return std::move(bytes_); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads typed fields back from one section of a loaded checkpoint. Every read checks bounds;
// running past the end, a shape that differs from the expected one, or bytes left over at
// Finish() throw brhpo::Error naming the file and the section.
class SectionReader {
 public:
  // Throws "missing section" if the checkpoint has no such section.
  SectionReader(const Checkpoint& checkpoint, const std::string& section);

  uint32_t U32();
  uint64_t U64();
  int64_t I64();
  float F32();
  double F64();
  std::string String();
  void Floats(float* data, int64_t n);
  // Reads a matrix that must have exactly rows x cols; `what` names it in the message.
  void MatrixInto(Eigen::MatrixXf* m, int64_t rows, int64_t cols, const std::string& what);
  void RowVectorInto(Eigen::RowVectorXf* v, int64_t n, const std::string& what);
  void VectorInto(Eigen::VectorXf* v, int64_t n, const std::string& what);
  // Throws unless every byte of the section was read.
  void Finish() const;

  // An error located at this file and section.
  [[noreturn]] void Fail(const std::string& message) const;
  size_t remaining() const { return bytes_->size() - pos_; }

 private:
  const char* Take(size_t n, const char* what);

  std::string file_;
  std::string section_;
  const std::string* bytes_;
  size_t pos_ = 0;
};

// FNV-1a 64-bit hash of a byte range (the checkpoint checksum).
uint64_t Fnv1a64(const void* data, size_t n, uint64_t seed = 0xcbf29ce484222325ULL);

}  // namespace brhpo
