// Bounded random-mutation fuzzer of Corridor's readers: the YAML readers
// (missions, campaigns, criteria, dispersions), the CBF reader and the
// campaign store readers (reports::read_store, montecarlo::ReadStoreInfo and
// ReadStoredTrial). Built with -DCORRIDOR_FUZZ=ON, run by
// scripts/fuzz/run.sh; never part of the default test suite.
//
// Each input is a corpus file (scripts/fuzz/corpus/{yaml,cbf,store}) with a
// few random mutations, chosen from a seeded generator so that a run is
// reproducible. A reader may accept an input or reject it with InputError;
// anything else is a finding and is saved under the findings directory:
//   - another exception type (bad input must be reported as bad input),
//   - std::bad_alloc under the address-space limit (unbounded allocation),
//   - an input taking longer than the per-input time limit (a hang),
//   - a crash: raw-byte store mutations run in a forked child (HDF5 itself
//     parses those bytes), so a signal there is counted, not fatal.
// The process runs under RLIMIT_AS (default 4 GiB) so that an allocation a
// header merely claims fails fast instead of exhausting the machine.
#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/config_node.h"
#include "core/common/error.h"
#include "core/h5/error.h"
#include "core/h5/h5.h"
#include "core/mission/mission.h"
#include "core/solver/cbf.h"
#include "dispersions/dispersion_set.h"
#include "montecarlo/campaign.h"
#include "montecarlo/rerun.h"
#include "montecarlo/store.h"
#include "reports/criteria.h"
#include "reports/store_reader.h"

namespace fs = std::filesystem;
using corridor::InputError;

namespace {

struct Options {
  std::string corpus = "scripts/fuzz/corpus";
  std::string findings = "fuzz-findings";
  std::string work = "";
  long long inputs = 100000;
  std::uint64_t seed = 1;
  double time_limit_s = 10.0;
  double memory_limit_gib = 4.0;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

std::vector<std::string> Files(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Tokens that have found defects in readers before: YAML specials, huge,
// negative and non-decimal numbers, structure characters.
const std::vector<std::string>& Tokens() {
  static const std::vector<std::string> t = {"~",
                                             "null",
                                             "\"40\"",
                                             "'7'",
                                             "0x8",
                                             "0o17",
                                             ".inf",
                                             "-.inf",
                                             ".nan",
                                             "1e308",
                                             "-1e308",
                                             "1e-320",
                                             "2000000000",
                                             "99999999999",
                                             "-1",
                                             "0",
                                             "-2147483648",
                                             "2147483647",
                                             "9223372036854775807",
                                             "{",
                                             "}",
                                             "[",
                                             "]",
                                             ":",
                                             ": ",
                                             "- ",
                                             "\n",
                                             "\n  ",
                                             "&a ",
                                             "*a",
                                             "!!str ",
                                             "!!binary ",
                                             "#",
                                             "\t",
                                             "|\n",
                                             ">\n",
                                             "? ",
                                             ",",
                                             "\"",
                                             "'",
                                             "\\",
                                             "VAR\n",
                                             "CON\n",
                                             "ACOORD\n",
                                             "BCOORD\n",
                                             "OBJACOORD\n",
                                             "F ",
                                             "Q ",
                                             "QR ",
                                             "L= ",
                                             "L+ ",
                                             "VER\n3\n",
                                             "\r\n",
                                             "\xef\xbb\xbf",
                                             std::string(1, '\0'),
                                             "1000000 1000000\n"};
  return t;
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::size_t Below(std::size_t n) {
    return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  bool Chance(double p) { return std::bernoulli_distribution(p)(rng_); }
  std::mt19937_64& rng() { return rng_; }

  // 1 to 8 mutations of `text`.
  std::string Mutate(std::string text, bool textual) {
    const std::size_t n = 1 + Below(8);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t at = Below(text.size() + 1);
      switch (Below(textual ? 8 : 5)) {
        case 0:  // flip a bit
          if (!text.empty()) text[Below(text.size())] ^= static_cast<char>(1u << Below(8));
          break;
        case 1:  // random byte
          if (!text.empty()) text[Below(text.size())] = static_cast<char>(Below(256));
          break;
        case 2:  // delete a range
          if (!text.empty()) text.erase(at, 1 + Below(std::min<std::size_t>(64, text.size())));
          break;
        case 3: {  // duplicate a range
          if (text.empty()) break;
          const std::size_t from = Below(text.size());
          const std::string piece = text.substr(from, 1 + Below(256));
          text.insert(at, piece);
          break;
        }
        case 4:  // insert random bytes
          for (std::size_t k = 0, m = 1 + Below(8); k < m; ++k) {
            text.insert(text.begin() + static_cast<std::ptrdiff_t>(std::min(at, text.size())),
                        static_cast<char>(Below(256)));
          }
          break;
        case 5:  // insert a token
        case 6:
          text.insert(at, Tokens()[Below(Tokens().size())]);
          break;
        case 7: {  // replace a number with a token
          const std::size_t digit = text.find_first_of("0123456789", at);
          if (digit == std::string::npos) break;
          const std::size_t end = text.find_first_not_of("0123456789.eE+-", digit);
          text.replace(digit, (end == std::string::npos ? text.size() : end) - digit,
                       Tokens()[Below(Tokens().size())]);
          break;
        }
      }
      if (text.size() > (1u << 20)) text.resize(1u << 20);
    }
    return text;
  }

 private:
  std::mt19937_64 rng_;
};

enum class Outcome { kAccepted, kRejected, kOtherException, kBadAlloc, kCrash, kSlow };

struct Tally {
  std::map<std::string, std::map<Outcome, long long>> counts;
  double slowest_s = 0.0;
  std::string slowest;
  long long findings = 0;
};

const char* Name(Outcome o) {
  switch (o) {
    case Outcome::kAccepted:
      return "accepted";
    case Outcome::kRejected:
      return "rejected (InputError)";
    case Outcome::kOtherException:
      return "OTHER EXCEPTION";
    case Outcome::kBadAlloc:
      return "BAD_ALLOC";
    case Outcome::kCrash:
      return "CRASH";
    case Outcome::kSlow:
      return "SLOW (hang)";
  }
  return "?";
}

template <typename Read>
Outcome Guarded(Read&& read, std::string& what) {
  try {
    read();
    return Outcome::kAccepted;
  } catch (const InputError&) {
    return Outcome::kRejected;
  } catch (const std::bad_alloc& e) {
    what = e.what();
    return Outcome::kBadAlloc;
  } catch (const std::exception& e) {
    what = e.what();
    return Outcome::kOtherException;
  }
}

// The YAML kinds, told apart by the corpus file name's prefix.
// Campaigns without `mission_text` read the mission file from `base_dir`.
void ReadYaml(const std::string& kind, const std::string& text, const std::string& base_dir,
              const std::optional<std::string>& mission_text) {
  if (kind == "mission") {
    corridor::mission::ParseMission(corridor::ConfigNode::LoadString(text, "fuzz.yaml"), text);
  } else if (kind == "campaign") {
    corridor::montecarlo::ParseCampaign(text, "fuzz.yaml", base_dir, mission_text);
  } else if (kind == "criteria") {
    corridor::reports::ParseCriteria(text, "fuzz.yaml");
  } else {
    const corridor::ConfigNode root = corridor::ConfigNode::LoadString(text, "fuzz.yaml");
    corridor::dispersions::ParseDispersionSet(root.Child("dispersions"));
  }
}

void ReadCbf(const std::string& text) {
  std::istringstream in(text);
  const corridor::socp::CbfModel model = corridor::socp::ParseCbf(in, "fuzz.cbf");
  corridor::socp::ToStandardForm(model);
}

void ReadStore(const std::string& path) {
  corridor::reports::ReadOptions o;
  o.trajectories = true;
  corridor::reports::ReadStore(path, o);
}

// The store readers of `corridor rerun` (and of a resume's ReadStoreInfo).
void ReadStoreForRerun(const std::string& path) {
  corridor::montecarlo::ReadRerunStoreInfo(path);
  corridor::montecarlo::ReadRerunStoredTrial(path, 0);
}

// One structural mutation of a store, through the HDF5 API: the schema
// mistakes a hand-edited or foreign store can have.
void MutateStore(const std::string& path, Mutator& m) {
  corridor::h5::File f = corridor::h5::File::Open(path, corridor::h5::OpenMode::kReadWrite);
  std::vector<std::string> datasets;
  for (const char* g : {"/trials", "/trials/inputs", "/cycles"}) {
    if (!f.IsGroup(g)) continue;
    for (const std::string& n : f.OpenGroup(g).DatasetNames())
      datasets.push_back(std::string(g) + "/" + n);
  }
  for (const std::string& g : f.OpenGroup("/trajectories").GroupNames()) {
    const std::string group = "/trajectories/" + g;
    for (const std::string& n : f.OpenGroup(group).DatasetNames()) {
      datasets.push_back(group + "/" + n);
    }
  }
  const std::vector<std::string> attributes = f.AttributeNames();
  for (std::size_t k = 0, n = 1 + m.Below(3); k < n; ++k) {
    switch (m.Below(6)) {
      case 0:  // drop a dataset
        if (!datasets.empty()) {
          const std::string d = datasets[m.Below(datasets.size())];
          if (f.IsDataset(d)) f.DeleteLink(d);
        }
        break;
      case 1:
      case 2: {  // replace a dataset by one of another length, type or content
        if (datasets.empty()) break;
        const std::string d = datasets[m.Below(datasets.size())];
        if (!f.IsDataset(d)) break;
        f.DeleteLink(d);
        const std::size_t rows = m.Below(12);
        const double specials[] = {0.0,    -1.0,         1e308,
                                   -1e308, std::nan(""), std::numeric_limits<double>::infinity(),
                                   5.0,    1.0};
        switch (m.Below(4)) {
          case 0: {
            std::vector<std::int64_t> v(rows);
            for (auto& x : v) x = static_cast<std::int64_t>(m.Below(8)) - 2;
            f.WriteDataset<std::int64_t>(d, v);
            break;
          }
          case 1: {
            std::vector<double> v(rows);
            for (auto& x : v) x = specials[m.Below(8)];
            f.WriteDataset<double>(d, v);
            break;
          }
          case 2: {
            std::vector<std::string> v(rows, "x");
            f.WriteDataset<std::string>(d, v);
            break;
          }
          default: {
            std::vector<std::uint8_t> v(rows, 1);
            f.WriteDataset<std::uint8_t>(d, v);
            break;
          }
        }
        break;
      }
      case 3:  // drop an attribute
        if (!attributes.empty()) {
          const std::string a = attributes[m.Below(attributes.size())];
          if (f.HasAttribute(a)) f.DeleteAttribute(a);
        }
        break;
      case 4: {  // an attribute of another type or value
        if (attributes.empty()) break;
        const std::string a = attributes[m.Below(attributes.size())];
        if (f.HasAttribute(a)) f.DeleteAttribute(a);
        switch (m.Below(3)) {
          case 0:
            f.SetAttribute(a, static_cast<std::int64_t>(m.Below(2000000)) - 1000);
            break;
          case 1:
            f.SetAttribute(a, std::string_view("not: [valid"));
            break;
          default:
            f.SetAttribute(a, -1.5);
            break;
        }
        break;
      }
      default:  // a stray group where a dataset belongs
        if (!datasets.empty()) {
          const std::string d = datasets[m.Below(datasets.size())];
          if (f.IsDataset(d)) {
            f.DeleteLink(d);
            f.CreateGroup(d);
          }
        }
        break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const std::string value = argv[i + 1];
    if (flag == "--corpus") {
      o.corpus = value;
    } else if (flag == "--findings") {
      o.findings = value;
    } else if (flag == "--work") {
      o.work = value;
    } else if (flag == "--inputs") {
      o.inputs = std::stoll(value);
    } else if (flag == "--seed") {
      o.seed = std::stoull(value);
    } else if (flag == "--time-limit-s") {
      o.time_limit_s = std::stod(value);
    } else if (flag == "--memory-limit-gib") {
      o.memory_limit_gib = std::stod(value);
    } else {
      std::cerr << "usage: corridor_fuzz_readers [--corpus DIR] [--findings DIR] [--work DIR] "
                   "[--inputs N] [--seed S] [--time-limit-s T] [--memory-limit-gib G]\n";
      return 2;
    }
  }
  const rlim_t limit = static_cast<rlim_t>(o.memory_limit_gib * 1024.0 * 1024.0 * 1024.0);
  const rlimit as{limit, limit};
  setrlimit(RLIMIT_AS, &as);

  const std::vector<std::string> yaml = Files(fs::path(o.corpus) / "yaml");
  const std::vector<std::string> cbf = Files(fs::path(o.corpus) / "cbf");
  const std::vector<std::string> stores = Files(fs::path(o.corpus) / "store");
  if (yaml.empty() || cbf.empty() || stores.empty()) {
    std::cerr << "corridor_fuzz_readers: the corpus '" << o.corpus
              << "' needs files under yaml/, cbf/ and store/\n";
    return 2;
  }
  const std::string work =
      o.work.empty()
          ? (fs::temp_directory_path() / fmt::format("corridor-fuzz-{}", ::getpid())).string()
          : o.work;
  fs::create_directories(work);
  fs::create_directories(o.findings);
  // Campaigns name their mission relative to themselves: the corpus mission
  // is laid out in the work directory as m.yaml.
  std::string mission_text;
  for (const std::string& y : yaml) {
    if (fs::path(y).filename().string().rfind("mission", 0) == 0) {
      mission_text = ReadAll(y);
      break;
    }
  }
  WriteAll(work + "/m.yaml", mission_text);

  std::map<std::string, std::string> texts;
  for (const auto* list : {&yaml, &cbf, &stores}) {
    for (const std::string& p : *list) texts[p] = ReadAll(p);
  }

  Mutator m(o.seed);
  Tally tally;
  const auto start = std::chrono::steady_clock::now();
  for (long long i = 0; i < o.inputs; ++i) {
    const std::size_t which = m.Below(10);  // 4 yaml : 4 cbf : 2 store
    std::string reader;
    std::string bytes;
    std::string what;
    Outcome outcome = Outcome::kAccepted;
    const auto t0 = std::chrono::steady_clock::now();
    if (which < 4) {
      const std::string& source = yaml[m.Below(yaml.size())];
      const std::string name = fs::path(source).filename().string();
      const std::string kind = name.substr(0, name.find_first_of("-."));
      reader = "yaml/" + kind;
      bytes = m.Mutate(texts[source], true);
      // Campaigns half the time with the mission's text, half from disk.
      const bool inline_mission = m.Chance(0.5);
      outcome = Guarded(
          [&]() {
            ReadYaml(kind, bytes, work,
                     inline_mission ? std::optional<std::string>(m.Mutate(mission_text, true))
                                    : std::nullopt);
          },
          what);
    } else if (which < 8) {
      const std::string& source = cbf[m.Below(cbf.size())];
      reader = "cbf";
      bytes = m.Mutate(texts[source], true);
      outcome = Guarded([&]() { ReadCbf(bytes); }, what);
    } else {
      const std::string& source = stores[m.Below(stores.size())];
      const std::string path = work + "/store.h5";
      WriteAll(path, texts[source]);
      if (m.Chance(0.7)) {
        reader = "store/structural";
        try {
          MutateStore(path, m);
        } catch (const std::exception&) {
          // A mutation HDF5 refuses leaves the store as it was.
        }
        bytes = ReadAll(path);
        outcome = Guarded([&]() { ReadStore(path); }, what);
        if (outcome == Outcome::kAccepted || outcome == Outcome::kRejected) {
          std::string w2;
          const Outcome o2 = Guarded([&]() { ReadStoreForRerun(path); }, w2);
          if (o2 != Outcome::kAccepted && o2 != Outcome::kRejected) {
            outcome = o2;
            what = "rerun reader: " + w2;
          }
        }
      } else {
        // Raw bytes go through libhdf5's own parser: isolate it in a child.
        reader = "store/raw-bytes";
        bytes = m.Mutate(texts[source], false);
        WriteAll(path, bytes);
        std::cout.flush();
        const pid_t pid = ::fork();
        if (pid == 0) {
          ::alarm(static_cast<unsigned>(o.time_limit_s) + 1);
          std::string w;
          Outcome c = Guarded([&]() { ReadStore(path); }, w);
          if (c == Outcome::kAccepted || c == Outcome::kRejected) {
            c = Guarded([&]() { ReadStoreForRerun(path); }, w);
          }
          std::_Exit(static_cast<int>(c));
        }
        int status = 0;
        ::waitpid(pid, &status, 0);
        if (WIFEXITED(status)) {
          outcome = static_cast<Outcome>(WEXITSTATUS(status));
        } else {
          outcome = WTERMSIG(status) == SIGALRM ? Outcome::kSlow : Outcome::kCrash;
          what = fmt::format("signal {}", WTERMSIG(status));
        }
      }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seconds > tally.slowest_s) {
      tally.slowest_s = seconds;
      tally.slowest = reader;
    }
    if (seconds > o.time_limit_s && outcome != Outcome::kCrash) outcome = Outcome::kSlow;
    ++tally.counts[reader][outcome];
    if (outcome != Outcome::kAccepted && outcome != Outcome::kRejected) {
      ++tally.findings;
      const std::string file =
          fmt::format("{}/{}-{}-{}", o.findings, i, reader.substr(0, reader.find('/')),
                      reader.substr(reader.find('/') + 1));
      WriteAll(file, bytes);
      std::cout << fmt::format("finding {}: input {} reader {}: {}: {}\n", file, i, reader,
                               Name(outcome), what.substr(0, 300));
    }
    if ((i + 1) % 10000 == 0) {
      std::cout << fmt::format(
          "{} inputs, {} findings, {:.0f} s\n", i + 1, tally.findings,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::cout.flush();
    }
  }
  const double total_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << fmt::format("\n{} inputs in {:.1f} s (seed {}), slowest input {:.3f} s ({})\n",
                           o.inputs, total_s, o.seed, tally.slowest_s, tally.slowest);
  for (const auto& [reader, counts] : tally.counts) {
    std::cout << fmt::format("  {:<18}", reader);
    for (const auto& [outcome, n] : counts) std::cout << fmt::format("  {} {}", Name(outcome), n);
    std::cout << "\n";
  }
  std::cout << fmt::format("findings: {}\n", tally.findings);
  std::error_code ec;
  if (o.work.empty()) fs::remove_all(work, ec);
  return tally.findings == 0 ? 0 : 1;
}
