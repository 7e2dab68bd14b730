// Every bad input of the corpus (tests/corpus/reliability,
// cases.tsv; the fuzzers' findings among them) and a few generated DICOM
// cases end with their exit code and one line naming the file and the
// problem. The table in docs/reliability.md is this test's output: the test
// fails when the two differ, and writes the current table beside the build.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_support.h"

namespace cranio::test {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string input, args, what;
  int exit_code = 0;
};

std::vector<Case> corpus_cases(const fs::path& dir) {
  std::ifstream in(dir / "cases.tsv");
  std::vector<Case> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    Case c;
    std::string code;
    std::getline(row, c.input, '\t');
    std::getline(row, c.args, '\t');
    std::getline(row, code, '\t');
    std::getline(row, c.what, '\t');
    c.exit_code = std::stoi(code);
    out.push_back(c);
  }
  return out;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// DICOM folders are made here from the phantom writer, not stored.
std::vector<Case> dicom_cases(const fs::path& out) {
  const RunResult p = run_cranio("phantom ct --size 16 16 8 --ordered-names -o '" + (out / "ct").string() + "'");
  EXPECT_EQ(p.exit_code, 0) << p.err;
  fs::resize_file(out / "ct" / "slice_0003.dcm", 600);
  fs::create_directories(out / "no_dicom");
  write_file(out / "no_dicom" / "readme.txt", "notes\n");
  fs::create_directories(out / "bad_dicom");
  write_file(out / "bad_dicom" / "a.dcm", std::string(128, '\0') + "DICM" + std::string(40, '\x7f'));
  return {
      {"ct (generated)", "surface {out}/ct -o {out}/s.ply", "DICOM: one slice of a series cut short", 3},
      {"no_dicom (generated)", "surface {out}/no_dicom -o {out}/s.ply", "a folder with no DICOM file", 3},
      {"bad_dicom (generated)", "surface {out}/bad_dicom -o {out}/s.ply", "DICOM preamble and magic, then garbage", 3}};
}

TEST(Reliability, EveryBadInputInTheCorpusEndsWithOneLineAndItsExitCode) {
  const fs::path corpus = fs::path(CRANIO_SOURCE_DIR) / "tests" / "corpus" / "reliability";
  ScratchDir out;
  std::vector<Case> cases = corpus_cases(corpus);
  ASSERT_GE(cases.size(), 20u) << "tests/corpus/reliability/cases.tsv was not read";
  for (const Case& c : dicom_cases(out.path())) cases.push_back(c);
  std::string table = "| input | what is wrong | exit | message |\n|---|---|---|---|\n";
  for (const Case& c : cases) {
    std::string args = replaced(c.args, "{file}", "'" + (corpus / c.input).string() + "'");
    args = replaced(args, "{tetra}", "'" + (corpus / "tetra.ply").string() + "'");
    args = replaced(args, "{out}", out.path().string());
    const RunResult r = run_cranio(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.input << ": " << r.err;
    // One line: cranio's own, with no library log before it.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.input << ": " << r.err;
    EXPECT_EQ(r.err.rfind("cranio: ", 0), 0u) << c.input << ": " << r.err;
    std::string message = r.err.substr(0, r.err.find('\n'));
    message = replaced(message, corpus.string() + "/", "");
    message = replaced(message, out.path().string() + "/", "");
    table += "| `" + c.input + "` | " + c.what + " | " + std::to_string(r.exit_code) + " | " +
             replaced(message, "|", "\\|") + " |\n";
  }
  const std::string doc = read_file(fs::path(CRANIO_SOURCE_DIR) / "docs" / "reliability.md");
  const std::string begin = "<!-- corpus table: begin -->\n", end = "<!-- corpus table: end -->";
  const std::size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos) << "docs/reliability.md has no corpus table markers";
  const std::string written = doc.substr(b + begin.size(), e - b - begin.size());
  const fs::path current = fs::current_path() / "reliability_table.md";
  write_file(current, table);
  EXPECT_EQ(written, table) << "docs/reliability.md's table is not what the corpus gives; the current table is in "
                            << current.string();
}

}  // namespace
}  // namespace cranio::test
