// The journal's integrity checks: a record whose hash does not match its
// payload ends the valid data exactly there, and a resume after a torn or
// corrupt tail re-flies the lost trials and gives the uninterrupted store.
#include <gtest/gtest.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/common/error.h"
#include "core/h5/h5.h"
#include "montecarlo/journal.h"
#include "montecarlo/record.h"
#include "montecarlo/runner.h"
#include "montecarlo/store.h"
#include "tests/montecarlo/record_samples.h"
#include "tests/montecarlo/test_util.h"

namespace corridor::montecarlo {
namespace {

using testing::CampaignText;
using testing::ExpectSameRecord;
using testing::ExpectSameStore;
using testing::ReadFile;
using testing::SampleRecord;
using testing::ScratchDir;
using testing::WriteCampaign;
using testing::WriteFile;

namespace fs = std::filesystem;

// Frame layout (record.h): 16 bytes of magic, kind and length, the payload,
// then the 8-byte hash.
constexpr std::size_t kFrameOverhead = 16 + 8;

TrialRecord Record(std::int64_t k) {
  TrialRecord r;
  r.trial_index = k;
  r.values.assign(TrialDoubleColumns().size(), 0.5 + static_cast<double>(k));
  r.inputs = {static_cast<double>(k)};
  return r;
}

// Writes a journal of a header and trials 0..2 and returns the byte offset
// of each trial's frame (and the end of the file last).
std::vector<std::size_t> WriteThreeRecords(const std::string& path) {
  std::vector<std::size_t> at;
  JournalWriter w(path, JournalHeader{3, 3, "now", "cfg", "mis", {}});
  for (std::int64_t k = 0; k < 3; ++k) {
    at.push_back(static_cast<std::size_t>(w.size()));
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(Record(k))));
  }
  at.push_back(static_cast<std::size_t>(w.size()));
  return at;
}

std::int64_t CountRecords(JournalReader& reader) {
  std::int64_t n = 0;
  while (auto r = reader.Next()) {
    EXPECT_EQ(r->trial_index, n);
    ++n;
  }
  return n;
}

TEST(JournalIntegrity, FramesHaveTheDocumentedSize) {
  const std::string payload = EncodeRecord(Record(0));
  EXPECT_EQ(FrameRecord(RecordKind::kTrial, payload).size(), payload.size() + kFrameOverhead);
  EXPECT_EQ(FrameRecord(RecordKind::kTrial, payload).substr(16, payload.size()), payload);
}

TEST(JournalIntegrity, AHashMismatchEndsTheValidDataAtThatRecord) {
  ScratchDir dir("journal-hash");
  const std::string path = dir / "j";
  const std::vector<std::size_t> at = WriteThreeRecords(path);
  {
    JournalReader intact(path);
    EXPECT_EQ(CountRecords(intact), 3);
    EXPECT_EQ(intact.valid_bytes(), at[3]);
  }
  // Flip one payload byte of trial 1: its length and framing stay intact,
  // only the hash disagrees.
  std::string bytes = ReadFile(path);
  bytes[at[1] + 16 + 3] = static_cast<char>(bytes[at[1] + 16 + 3] ^ 0x40);
  WriteFile(path, bytes);
  {
    JournalReader reader(path);
    EXPECT_EQ(CountRecords(reader), 1);
    EXPECT_EQ(reader.valid_bytes(), at[1]);
  }
  // The same with the stored hash itself damaged.
  bytes = ReadFile(path);
  bytes[at[1] + 16 + 3] = static_cast<char>(bytes[at[1] + 16 + 3] ^ 0x40);  // restore
  bytes[at[2] - 1] = static_cast<char>(bytes[at[2] - 1] ^ 0x01);
  WriteFile(path, bytes);
  {
    JournalReader reader(path);
    EXPECT_EQ(CountRecords(reader), 1);
    EXPECT_EQ(reader.valid_bytes(), at[1]);
  }
  // A damaged magic number also stops the reader.
  bytes[at[2] - 1] = static_cast<char>(bytes[at[2] - 1] ^ 0x01);  // restore
  bytes[at[2]] = static_cast<char>(bytes[at[2]] ^ 0x01);
  WriteFile(path, bytes);
  {
    JournalReader reader(path);
    EXPECT_EQ(CountRecords(reader), 2);
    EXPECT_EQ(reader.valid_bytes(), at[2]);
  }
}

TEST(JournalIntegrity, EveryTruncationKeepsTheWholeRecordsBeforeIt) {
  ScratchDir dir("journal-cut");
  const std::string path = dir / "j";
  const std::vector<std::size_t> at = WriteThreeRecords(path);
  const std::string bytes = ReadFile(path);
  // Cut the file at every length inside the last two records.
  for (std::size_t cut = at[1]; cut < at[3]; ++cut) {
    WriteFile(path, bytes.substr(0, cut));
    JournalReader reader(path);
    const std::int64_t whole = cut >= at[2] ? 2 : 1;
    ASSERT_EQ(CountRecords(reader), whole) << "cut at " << cut;
    ASSERT_EQ(reader.valid_bytes(), at[static_cast<std::size_t>(whole)]) << "cut at " << cut;
  }
}

TEST(JournalIntegrity, AppendingTruncatesATornTail) {
  ScratchDir dir("journal-append");
  const std::string path = dir / "j";
  const std::vector<std::size_t> at = WriteThreeRecords(path);
  std::string bytes = ReadFile(path);
  WriteFile(path, bytes.substr(0, at[2] + 7));  // trial 2 torn after 7 bytes
  std::uint64_t valid = 0;
  {
    JournalReader reader(path);
    EXPECT_EQ(CountRecords(reader), 2);
    valid = reader.valid_bytes();
  }
  {
    JournalWriter w(path, valid);
    EXPECT_EQ(w.size(), at[2]);
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(Record(2))));
  }
  EXPECT_EQ(ReadFile(path), bytes);
  JournalReader reader(path);
  EXPECT_EQ(CountRecords(reader), 3);
}

RunOptions Options(const std::string& out, int threads) {
  RunOptions o;
  o.out_path = out;
  o.threads = threads;
  o.progress = false;
  return o;
}

// Stops a campaign after `after` commits and returns the stored count.
std::int64_t RunUntil(const CampaignConfig& c, const std::string& out, std::int64_t after) {
  volatile std::sig_atomic_t stop = 0;
  RunOptions o = Options(out, 1);
  o.stop = &stop;
  o.on_commit = [&stop, after](std::int64_t committed) {
    if (committed >= after) stop = SIGTERM;
  };
  const RunResult r = RunCampaign(c, o);
  EXPECT_TRUE(r.stopped);
  return r.trials_stored;
}

// Byte offsets of the trial frames in a journal, from its valid length after
// each record.
std::vector<std::uint64_t> FrameEnds(const std::string& journal) {
  std::vector<std::uint64_t> ends;
  JournalReader reader(journal);
  ends.push_back(reader.valid_bytes());
  while (reader.Next()) ends.push_back(reader.valid_bytes());
  return ends;
}

TEST(JournalIntegrity, ResumeAfterATornOrCorruptTailGivesTheUninterruptedStore) {
  ScratchDir dir("journal-resume");
  const CampaignConfig c =
      LoadCampaign(WriteCampaign(dir, "c.yaml", CampaignText(20, "{every: 3}")));
  RunCampaign(c, Options(dir / "full.h5", 2));

  for (const bool corrupt : {false, true}) {
    const std::string store = dir / (corrupt ? "corrupt.h5" : "torn.h5");
    const std::string journal = JournalPath(store);
    const std::int64_t stored = RunUntil(c, store, 8);
    ASSERT_GE(stored, 8);
    ASSERT_LT(stored, 20);
    // The store of the stopped run says how many rows it holds, and holds them.
    {
      const h5::File f = h5::File::Open(store);
      EXPECT_EQ(f.GetAttribute<std::int64_t>("trials_stored"), stored);
      EXPECT_EQ(f.OpenDataset("/trials/trial_index").Rows(), static_cast<std::uint64_t>(stored));
    }
    const std::vector<std::uint64_t> ends = FrameEnds(journal);
    ASSERT_EQ(ends.size(), static_cast<std::size_t>(stored) + 1);
    std::string bytes = ReadFile(journal);
    ASSERT_EQ(bytes.size(), ends.back());
    if (corrupt) {
      // A flipped byte inside the payload of the fourth-from-last record:
      // that record and every one after it are flown again.
      const std::size_t k = ends.size() - 4;
      bytes[ends[k] + 20] = static_cast<char>(bytes[ends[k] + 20] ^ 0x10);
    } else {
      // Half of a next record (a write cut short by a crash).
      const std::string next = FrameRecord(RecordKind::kTrial, EncodeRecord(Record(stored)));
      bytes += next.substr(0, next.size() / 2);
    }
    WriteFile(journal, bytes);
    {
      JournalReader reader(journal);
      EXPECT_EQ(CountRecords(reader), corrupt ? stored - 3 : stored);
    }
    RunOptions again = Options(store, 2);
    again.resume = true;
    again.progress = true;  // the last progress line counts the resumed trials' failures too
    ::testing::internal::CaptureStderr();
    const RunResult r = RunCampaign(c, again);
    const std::string progress = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(progress.find("corridor run: 20/20 trials (100 %)"), std::string::npos) << progress;
    EXPECT_EQ(progress.substr(progress.rfind("failures ")), "failures 0\n") << progress;
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.trials_flown, 20 - (corrupt ? stored - 3 : stored)) << store;
    EXPECT_EQ(r.failed, 0);  // every trial of this campaign flies to the final time
    EXPECT_FALSE(fs::exists(journal));
    ExpectSameStore(dir / "full.h5", store);
    EXPECT_EQ(h5::File::Open(store).GetAttribute<std::int64_t>("trials_stored"), 20);
  }
}

TEST(Journal, HeaderAndRecordsReadBackAfterAnAppendingReopen) {
  ScratchDir dir("journal-reopen");
  const std::string path = dir / "c.journal";
  const JournalHeader header{20261212,
                             4,
                             "2026-12-17T05:00:00Z",
                             "config text",
                             "mission text",
                             {{"../vehicles/cl.csv", "mach\\alpha_deg, 0\n"}, {"atm.csv", ""}}};
  std::uint64_t after_first = 0;
  {
    JournalWriter w(path, header);
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(SampleRecord(0, 2, true))));
    after_first = w.size();
    w.Write("torn tail");  // not a whole record: dropped by the reopen below
  }
  {
    JournalReader r(path);
    ASSERT_TRUE(r.Next().has_value());
    EXPECT_FALSE(r.Next().has_value());
    EXPECT_EQ(r.valid_bytes(), after_first);
  }
  {
    JournalWriter w(path, after_first);
    w.Write(FrameRecord(RecordKind::kTrial, EncodeRecord(SampleRecord(1, 0, false))));
    w.Sync();
  }
  JournalReader r(path);
  EXPECT_EQ(r.header().seed, header.seed);
  EXPECT_EQ(r.header().trials_planned, header.trials_planned);
  EXPECT_EQ(r.header().created_utc, header.created_utc);
  EXPECT_EQ(r.header().config_yaml, header.config_yaml);
  EXPECT_EQ(r.header().mission_yaml, header.mission_yaml);
  EXPECT_EQ(r.header().mission_files, header.mission_files);
  const auto first = r.Next();
  const auto second = r.Next();
  ASSERT_TRUE(first && second);
  ExpectSameRecord(*first, SampleRecord(0, 2, true));
  ExpectSameRecord(*second, SampleRecord(1, 0, false));
  EXPECT_FALSE(r.Next().has_value());
}

TEST(Journal, RefusesAJournalOfAnotherPayloadVersion) {
  ScratchDir dir("journal-version");
  const std::string path = dir / "old.journal";
  std::string header = EncodeHeader(JournalHeader{1, 1, "t", "c", "m", {}});
  header[0] = static_cast<char>(header[0] - 1);  // the previous payload version
  testing::WriteFile(path, FrameRecord(RecordKind::kHeader, header));
  try {
    JournalReader reader(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string previous = "payload version " + std::to_string(kPayloadVersion - 1);
    EXPECT_NE(std::string(e.what()).find(previous), std::string::npos) << e.what();
  }
}

TEST(Journal, AMissingOrHeaderlessJournalIsAnInputError) {
  ScratchDir dir("journal-missing");
  EXPECT_THROW(JournalReader(dir / "none.journal"), InputError);
  testing::WriteFile(dir / "empty.journal", "");
  EXPECT_THROW(JournalReader(dir / "empty.journal"), InputError);
}

}  // namespace
}  // namespace corridor::montecarlo
