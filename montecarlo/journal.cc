#include "montecarlo/journal.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "core/common/error.h"
#include "montecarlo/byte_codec.h"

namespace corridor::montecarlo {
namespace {

constexpr std::uint32_t kMagic = 0x43524a31u;

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

void WriteAll(int fd, const char* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(
          fmt::format("cannot write the journal '{}': {}", path, std::strerror(errno)));
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

std::string FrameRecord(RecordKind kind, const std::string& payload) {
  ByteEncoder e;
  e.Put<std::uint32_t>(kMagic);
  e.Put<std::uint32_t>(static_cast<std::uint32_t>(kind));
  e.Put<std::uint64_t>(payload.size());
  std::string out = e.Take();
  out += payload;
  ByteEncoder tail;
  tail.Put<std::uint64_t>(Fnv1a(payload));
  out += tail.Take();
  return out;
}

std::string EncodeHeader(const JournalHeader& h) {
  ByteEncoder e;
  e.Put<std::uint32_t>(kPayloadVersion);
  e.Put<std::uint64_t>(h.seed);
  e.Put<std::int64_t>(h.trials_planned);
  e.PutString(h.created_utc);
  e.PutString(h.config_yaml);
  e.PutString(h.mission_yaml);
  e.Put<std::uint64_t>(h.mission_files.size());
  for (const auto& [name, text] : h.mission_files) {
    e.PutString(name);
    e.PutString(text);
  }
  return e.Take();
}

JournalReader::JournalReader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    throw InputError(path, 0, "",
                     fmt::format("cannot open the campaign journal: {}", std::strerror(errno)));
  }
  RecordKind kind{};
  std::string payload;
  if (!ReadFrame(kind, payload) || kind != RecordKind::kHeader) {
    ::close(fd_);
    throw InputError(path, 0, "", "the campaign journal has no intact header");
  }
  std::uint32_t version = 0;
  try {
    ByteDecoder d(payload);
    version = d.Get<std::uint32_t>();
    if (version == kPayloadVersion) {
      header_.seed = d.Get<std::uint64_t>();
      header_.trials_planned = d.Get<std::int64_t>();
      header_.created_utc = d.GetString();
      header_.config_yaml = d.GetString();
      header_.mission_yaml = d.GetString();
      const auto files = d.Get<std::uint64_t>();
      for (std::uint64_t i = 0; i < files; ++i) {
        std::string name = d.GetString();
        header_.mission_files[std::move(name)] = d.GetString();
      }
    }
  } catch (const std::runtime_error&) {
    ::close(fd_);
    throw InputError(path, 0, "", "the campaign journal's header is malformed");
  }
  if (version != kPayloadVersion) {
    ::close(fd_);
    throw InputError(path, 0, "",
                     fmt::format("a campaign journal of payload version {} (written by another "
                                 "version of Corridor; this one reads version {}): run the "
                                 "campaign again without --resume",
                                 version, kPayloadVersion));
  }
}

JournalReader::~JournalReader() {
  if (fd_ >= 0) ::close(fd_);
}

bool JournalReader::ReadFrame(RecordKind& kind, std::string& payload) {
  auto read_exact = [this](char* dst, std::size_t n) {
    while (n > 0) {
      const ssize_t r = ::read(fd_, dst, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      dst += r;
      n -= static_cast<std::size_t>(r);
    }
    return true;
  };
  char head[16];
  if (!read_exact(head, sizeof head)) return false;
  std::uint32_t magic = 0;
  std::uint32_t k = 0;
  std::uint64_t n = 0;
  std::memcpy(&magic, head, 4);
  std::memcpy(&k, head + 4, 4);
  std::memcpy(&n, head + 8, 8);
  if (magic != kMagic || n > (std::uint64_t{1} << 40)) return false;
  payload.resize(n);
  if (!read_exact(payload.data(), n)) return false;
  std::uint64_t hash = 0;
  if (!read_exact(reinterpret_cast<char*>(&hash), sizeof hash)) return false;
  if (hash != Fnv1a(payload)) return false;
  kind = static_cast<RecordKind>(k);
  valid_bytes_ += 16 + n + 8;
  return true;
}

std::optional<TrialRecord> JournalReader::Next() {
  RecordKind kind{};
  std::string payload;
  const std::uint64_t before = valid_bytes_;
  if (!ReadFrame(kind, payload)) return std::nullopt;
  if (kind != RecordKind::kTrial) {
    valid_bytes_ = before;
    return std::nullopt;
  }
  try {
    return DecodeRecord(payload);
  } catch (const std::runtime_error&) {
    valid_bytes_ = before;
    return std::nullopt;
  }
}

JournalWriter::JournalWriter(const std::string& path, const JournalHeader& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("cannot create the journal '{}': {}", path, std::strerror(errno)));
  }
  Write(FrameRecord(RecordKind::kHeader, EncodeHeader(header)));
  Sync();
}

JournalWriter::JournalWriter(const std::string& path, std::uint64_t append_at) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(append_at)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(append_at), SEEK_SET) < 0) {
    throw std::runtime_error(
        fmt::format("cannot reopen the journal '{}': {}", path, std::strerror(errno)));
  }
  size_ = append_at;
}

JournalWriter::~JournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void JournalWriter::Write(const std::string& bytes) {
  WriteAll(fd_, bytes.data(), bytes.size(), path_);
  size_ += bytes.size();
}

void JournalWriter::Sync() {
  if (::fsync(fd_) != 0) {
    throw std::runtime_error(
        fmt::format("cannot sync the journal '{}': {}", path_, std::strerror(errno)));
  }
}

}  // namespace corridor::montecarlo
