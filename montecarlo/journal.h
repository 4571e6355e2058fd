#pragma once
// The append-only journal the runner commits trials to.
//
// The journal (`<store>.journal`) is the campaign's crash-safe record. It is
// a header record followed by one record per committed trial, in trial_index
// order. Each record is framed as
//   u32 magic 0x43524a31 ("CRJ1"), u32 kind, u64 payload bytes, payload,
//   u64 FNV-1a hash of the payload
// in the machine's native byte order (the journal is a private working file
// of one machine, never a product format). A trial's payload is
// EncodeRecord() of montecarlo/record.h. A record is committed once its
// bytes have been handed to the operating system with write(2): it survives
// the death of the process (kill -9) from then on, and a power loss once the
// journal has been fsync'ed at the next checkpoint. A record cut short by a
// crash fails its frame or hash check; readers stop at the last whole record
// and resume truncates the file there.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "montecarlo/record.h"

namespace corridor::montecarlo {

// What the journal's header records: the campaign as it was started.
struct JournalHeader {
  std::uint64_t seed = 0;
  std::int64_t trials_planned = 0;
  std::string created_utc;
  std::string config_yaml;
  std::string mission_yaml;
  // The mission's data files (mission::Mission::data_files): name -> text.
  std::map<std::string, std::string> mission_files;
};

enum class RecordKind : std::uint32_t { kHeader = 1, kTrial = 2 };

// Frames a payload as one journal record.
std::string FrameRecord(RecordKind kind, const std::string& payload);
std::string EncodeHeader(const JournalHeader& header);

// Reads a journal sequentially. Construction reads the header (throws
// InputError when the file is missing, its header is not intact, or it was
// written by a version of Corridor with another payload version).
class JournalReader {
 public:
  explicit JournalReader(const std::string& path);
  ~JournalReader();
  JournalReader(const JournalReader&) = delete;
  JournalReader& operator=(const JournalReader&) = delete;

  const JournalHeader& header() const { return header_; }
  // The next whole trial record, or nothing at the end of the valid data
  // (end of file, or a torn or corrupt record).
  std::optional<TrialRecord> Next();
  // Bytes of whole, valid records read so far (header included).
  std::uint64_t valid_bytes() const { return valid_bytes_; }

 private:
  bool ReadFrame(RecordKind& kind, std::string& payload);
  std::string path_;
  int fd_ = -1;
  JournalHeader header_;
  std::uint64_t valid_bytes_ = 0;
};

// Appends framed records to a journal with write(2).
class JournalWriter {
 public:
  // Creates (truncating) a journal holding `header`, or, with `append_at`,
  // opens an existing one and truncates it to that many bytes (the valid
  // length found by a JournalReader). Throws std::runtime_error on I/O errors.
  JournalWriter(const std::string& path, const JournalHeader& header);
  JournalWriter(const std::string& path, std::uint64_t append_at);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Writes the bytes (whole framed records) before returning.
  void Write(const std::string& bytes);
  // fsync(2): the records written so far survive a power loss.
  void Sync();
  std::uint64_t size() const { return size_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

}  // namespace corridor::montecarlo
