// the foundations: where an error is, files written all-or-nothing, numbers as text, CSV cells.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "base/angles.h"
#include "base/csv.h"
#include "base/error.h"
#include "base/files.h"
#include "base/format.h"
#include "base/suggest.h"

namespace tacksim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tacksim_base_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST(ErrorTest, WhereNamesFileLineAndColumnAndTheErrorPutsTheKeyAfter) {
  EXPECT_EQ(Where("x.yaml", 12, 3), "x.yaml:12:3");
  EXPECT_EQ(Where("x.csv", 7), "x.csv:7");
  EXPECT_EQ(Where("--set a=1"), "--set a=1");
  try {
    ThrowInputError(Where("x.yaml", 12, 3), "wind.blowers[1].speed_mps", "must be > 0");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "x.yaml:12:3: wind.blowers[1].speed_mps: must be > 0");
  }
}

TEST_F(FilesTest, AnOutputSetWritesEveryFileAndCreatesTheDirectories) {
  OutputSet o;
  o.Add(Path("a/b/one.txt"), "1");
  o.Add(Path("a/two.txt"), "22");
  o.Commit();
  EXPECT_EQ(ReadTextFile(Path("a/b/one.txt")), "1");
  EXPECT_EQ(ReadTextFile(Path("a/two.txt")), "22");
  // no temporary file stays beside them.
  long files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir_)) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST_F(FilesTest, AFailedOutputSetLeavesNothingBehind) {
  // the second file cannot be written (its parent is a file), so the first must not appear either.
  std::ofstream(Path("blocker")) << "x";
  OutputSet o;
  o.Add(Path("new/one.txt"), "1");
  o.Add(Path("blocker/two.txt"), "2");
  EXPECT_THROW(o.Commit(), InputError);
  EXPECT_FALSE(fs::exists(Path("new")));
  long entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) entries += e.path().filename() != "blocker";
  EXPECT_EQ(entries, 0);
}

TEST_F(FilesTest, AStagedDirAppearsOnlyOnCommitAndIsGoneWhenDropped) {
  // while it is built, the target is only reserved: empty but for its lock.
  const auto entries = [&](const std::string& d) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  };
  {
    StagedDir d(Path("out"), "choose another");
    std::ofstream(d.path() + "/f.txt") << "x";
    EXPECT_EQ(entries(Path("out")), std::vector<std::string>{kLockFileName});
  }
  EXPECT_FALSE(fs::exists(Path("out")));
  EXPECT_TRUE(fs::is_empty(dir_));
  StagedDir d(Path("out"), "choose another");
  std::ofstream(d.path() + "/f.txt") << "x";
  d.Commit();
  EXPECT_EQ(ReadTextFile(Path("out/f.txt")), "x");
  EXPECT_EQ(entries(Path("out")), std::vector<std::string>{"f.txt"});  // no lock, no reservation left
  EXPECT_EQ(entries(dir_.string()), std::vector<std::string>{"out"});  // no temporary beside it
  try {
    StagedDir again(Path("out"), "choose another");
    FAIL() << "an existing directory was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("out: exists; choose another"));
  }
}

TEST_F(FilesTest, AnUnreadableFileIsNamedWithItsReferrer) {
  try {
    ReadTextFile(Path("nope.yaml"), "x.yaml:3:10: extends");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "x.yaml:3:10: extends: cannot read file '" + Path("nope.yaml") + "'");
  }
}

TEST(FormatTest, ShortestTextReadsBackToTheSameDouble) {
  for (const double v : {0.1, 1.0 / 3.0, 2.5e-300, -1234.5678, 9.81, kPi}) {
    const std::string s = FormatDouble(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
  }
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(kInf), "inf");
  EXPECT_EQ(FormatDouble(-kInf), "-inf");
  EXPECT_EQ(FormatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatDouble(-std::numeric_limits<double>::quiet_NaN()), "nan");  // to_chars would say -nan
  EXPECT_EQ(FormatFixed(0.12345, 3), "0.123");
  EXPECT_EQ(FormatFixed(kInf, 3), "");
}

TEST(FormatTest, AQuotedValueIsCutToFortyCharactersAndShowsControlCharactersAsQuestionMarks) {
  EXPECT_EQ(Quoted("abc"), "'abc'");
  EXPECT_EQ(Quoted(std::string(40, 'x')), "'" + std::string(40, 'x') + "'");
  EXPECT_EQ(Quoted(std::string(41, 'x')), "'" + std::string(40, 'x') + "...'");
  EXPECT_EQ(Quoted(std::string("a\nb\0c", 5)), "'a?b?c'");
  // a character of several bytes counts once and is never cut inside.
  EXPECT_EQ(Quoted(std::string(39, 'x') + "\xC3\xA9\xC3\xA9"), "'" + std::string(39, 'x') + "\xC3\xA9...'");
  EXPECT_EQ(OneLine("two\nlines"), "two?lines");
  EXPECT_EQ(OneLine(std::string(700, 'y')), std::string(kMaxErrorLine, 'y') + "...");
}

TEST(FormatTest, ADecimalNumberIsReadWholeAndNothingElseIs) {
  double v = 0.0;
  for (const auto& [text, want] : std::vector<std::pair<const char*, double>>{
           {"1.5", 1.5}, {"-0.25", -0.25}, {"+2", 2.0}, {"1e-3", 1e-3}, {".5", 0.5}, {"3E2", 300.0}}) {
    EXPECT_TRUE(ParseDecimal(text, &v)) << text;
    EXPECT_EQ(v, want) << text;
  }
  for (const char* bad : {"", "0x1p3", "inf", "-inf", "+inf", "nan", "infinity", " 1", "1 ", "1.5x", "1e999", "--1", "+-1", "+"})
    EXPECT_FALSE(ParseDecimal(bad, &v)) << bad;
  EXPECT_FALSE(ParseDecimal(std::string("1\0" "5", 3), &v));  // a NUL inside
}

TEST(AngleTest, WrapAngleLandsInTheHalfOpenCircle) {
  constexpr double kTol = 1e-12;  // a few ulps of 2π
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, kTol);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, kTol);
  EXPECT_NEAR(WrapAngle(0.5 + 4.0 * kPi), 0.5, kTol);
}

TEST(AngleTest, WrapAngleGivesRemaindersBitsInsideTheCircleAndAtItsEnds) {
  // the fast path returns its argument inside (-pi, pi]: exactly what remainder gives there.
  const auto by_remainder = [](double a) {
    a = std::remainder(a, 2.0 * kPi);
    return a <= -kPi ? a + 2.0 * kPi : a;
  };
  std::vector<double> angles = {0.0, -0.0, kPi, -kPi, 2.0 * kPi, -2.0 * kPi, 1e-300, -1e-300, 1e300, -1e300};
  for (const double edge : {kPi, -kPi}) {
    angles.push_back(std::nextafter(edge, 0.0));
    angles.push_back(std::nextafter(edge, edge * 2.0));
  }
  for (int i = -4000; i <= 4000; ++i) angles.push_back(i * 0.00173 * kPi);
  for (const double a : angles) {
    const double got = WrapAngle(a), want = by_remainder(a);
    EXPECT_EQ(std::memcmp(&got, &want, sizeof got), 0) << a << ": " << got << " against " << want;
  }
}

TEST(CsvTest, RecordsDropTheByteOrderMarkLineEndsEmptyLinesAndUnquotedSpaces) {
  const std::vector<CsvRow> rows = ReadCsv("\xEF\xBB\xBFt,x\r\n1, 2 \n\n3,4", "a.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].cells, (std::vector<std::string>{"t", "x"}));
  EXPECT_EQ(rows[1].cells, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(rows[2].line, 4);  // the empty line 3 is skipped, not renumbered
  EXPECT_EQ(rows[2].cells, (std::vector<std::string>{"3", "4"}));
}

TEST(CsvTest, QuotedFieldsKeepCommasQuotesSpacesAndLineBreaks) {
  // a Motive take's notes, as Motive and spreadsheets write them.
  const std::string text =
      "Format Version,1.23,Take Notes,\"pool test, blowers at 2.5 m/s\",Units,Meters\n"
      "a,\"say \"\"hi\"\"\", \" padded \" ,\"two\nlines\",\"\"\n"
      "after,it\n";
  const std::vector<CsvRow> rows = ReadCsv(text, "take.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].cells, (std::vector<std::string>{"Format Version", "1.23", "Take Notes",
                                                     "pool test, blowers at 2.5 m/s", "Units", "Meters"}));
  EXPECT_EQ(rows[1].cells, (std::vector<std::string>{"a", "say \"hi\"", " padded ", "two\nlines", ""}));
  EXPECT_EQ(rows[2].line, 4);  // the quoted line break counts
  EXPECT_EQ(CsvCells("1,\"x,y\",3"), (std::vector<std::string>{"1", "x,y", "3"}));
}

TEST(CsvTest, AFieldIsQuotedOnlyWhenItMustBeAndReadsBackAsItWas) {
  EXPECT_EQ(CsvField("take_01"), "take_01");
  EXPECT_EQ(CsvField(""), "");
  for (const std::string& cell : {std::string("a,b"), std::string("say \"hi\""), std::string(" padded "),
                                  std::string("two\nlines")}) {
    EXPECT_EQ(CsvField(cell).front(), '"') << cell;
    EXPECT_EQ(ReadCsv(CsvField(cell) + ",x\n", "f.csv")[0].cells[0], cell);
  }
}

TEST(CsvTest, AnUnterminatedQuoteIsNamedWithTheLineItOpensOn) {
  try {
    ReadCsv("t,x\n1,2\n3,\"open\n4,5\n", "bad.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "bad.csv:3: a quoted field is never closed");
  }
}

TEST(SuggestTest, EditDistanceCountsEditsAndTheClosestNameIsOfferedOnlyWhenClose) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("seed", "seed"), 0);
  EXPECT_EQ(EditDistance("sede", "seed"), 1);   // two neighbours swapped: one edit
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  const std::vector<std::string> flags = {"--seed", "--set", "--out", "--policy"};
  EXPECT_EQ(ClosestMatch("--sede", flags), "--seed");
  EXPECT_EQ(ClosestMatch("--ot", flags), "--out");
  EXPECT_EQ(ClosestMatch("--video-codec", flags), "");  // nothing near: no guess
  EXPECT_EQ(ClosestMatch("luff_dge", {"luff_deg", "camber"}), "luff_deg");
}

}  // namespace
}  // namespace tacksim
