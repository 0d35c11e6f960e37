// SPDX-License-Identifier: MIT
// CSV step files: named columns, comments, and errors naming file, line and column.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/ident/step_data.h"

namespace cmg::core {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string messageOf(const std::string& path, const char* t = "t") {
  try {
    readStepCsv(path, t);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IdentStepCsv, ReadsNamedColumnsAndSkipsComments) {
  std::string text = "# step test\ntime,u,extra,y\n";
  for (int k = 0; k < 10; ++k)
    text += std::to_string(0.1 * k) + "," + (k >= 3 ? "1" : "0") + ",9," + std::to_string(k) + "\n";
  const std::string path = writeTemp("ident_ok.csv", text);
  const StepData d = readStepCsv(path, "time", "u", "y");
  ASSERT_EQ(d.size(), 10u);
  EXPECT_DOUBLE_EQ(d.y[4], 4.0);
  EXPECT_EQ(locateStep(d).index, 3u);
}

TEST(IdentStepCsv, BadNumberNamesFileLineAndColumn) {
  std::string text = "t,u,y\n";
  for (int k = 0; k < 10; ++k) text += std::to_string(k) + ",1," + (k == 4 ? "abc" : "2") + "\n";
  const std::string path = writeTemp("ident_bad.csv", text);
  const std::string msg = messageOf(path);
  EXPECT_NE(msg.find(path + ":6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'y'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("abc"), std::string::npos) << msg;
}

TEST(IdentStepCsv, MissingColumnAndMissingFile) {
  const std::string path = writeTemp("ident_nocol.csv", "a,u,y\n0,0,0\n");
  const std::string msg = messageOf(path);
  EXPECT_NE(msg.find("no column 't'"), std::string::npos) << msg;
  EXPECT_NE(messageOf("/nonexistent/x.csv").find("cannot read"), std::string::npos);
  std::string back = "t,u,y\n0,0,0\n1,0,0\n0.5,1,1\n";
  const std::string p2 = writeTemp("ident_back.csv", back);
  EXPECT_NE(messageOf(p2).find(p2 + ":4: column 't'"), std::string::npos) << messageOf(p2);
}

std::string uniqueName(const std::string& stem) {
  return stem + "_" + std::to_string(::getpid()) + ".csv";
}

// The reader parses cells in place (no std::string per cell); what it accepts and the values
// it reads are those of strtod, as before: signs, exponents, hex, padding, quotes, CRLF, a
// trailing comma and a last line without a newline.
TEST(IdentStepCsv, ReadsEveryNumberStrtodReadsWithTheSameValue) {
  const char* cells[] = {"+1.5",
                         "0x1p-2",
                         " 2.5 ",
                         "\"3\"",
                         "-0",
                         "1e-300",
                         "7.",
                         ".5e1",
                         "12345678901234567890",
                         "4.9406564584124654e-324"};
  std::string text = "t,u,y,extra\r\n";
  for (int k = 0; k < 10; ++k)
    text += std::to_string(k) + "," + (k >= 5 ? "1" : "0") + "," + cells[k] + ",x,\r\n";
  text.resize(text.size() - 2);  // the last line ends without a newline
  const std::string path = writeTemp(uniqueName("ident_strtod"), text);
  const StepData d = readStepCsv(path);
  ASSERT_EQ(d.size(), 10u);
  for (int k = 0; k < 10; ++k) {
    std::string c = cells[k];
    c.erase(0, c.find_first_not_of(" \""));
    c.erase(c.find_last_not_of(" \"") + 1);
    EXPECT_EQ(d.y[static_cast<std::size_t>(k)], std::strtod(c.c_str(), nullptr)) << cells[k];
  }
}

TEST(IdentStepCsv, OverflowUnderflowAndEmptyCellsAreNotNumbers) {
  for (const char* bad : {"1e999", "1e-400", "", "1.5x", "nan", "inf", "--1"}) {
    std::string text = "t,u,y\n";
    for (int k = 0; k < 10; ++k) text += std::to_string(k) + ",1," + (k == 7 ? bad : "2") + "\n";
    const std::string path = writeTemp(uniqueName("ident_badnum"), text);
    const std::string msg = messageOf(path);
    EXPECT_NE(msg.find(path + ":9: column 'y': '" + bad + "' is not a number"), std::string::npos)
        << bad << ": " << msg;
  }
}

TEST(IdentStepCsv, ShortRowNamesTheMissingColumnAndItsCellCount) {
  const std::string path = writeTemp(uniqueName("ident_short"), "t,u,y\n0,0,0\n1,0\n2,1,1\n");
  const std::string msg = messageOf(path);
  EXPECT_NE(msg.find(path + ":3: 2 cells, column 'y' is missing"), std::string::npos) << msg;
}

// The reader takes the file in chunks of a few hundred KiB: rows that straddle a chunk edge, a
// comment line longer than a chunk and a last row without a newline read as in one piece.
TEST(IdentStepCsv, RowsAcrossChunkEdgesAndALineLongerThanAChunkReadWhole) {
  std::string text = "t,u,y\n";
  std::vector<double> expected;
  const int rows = 60000;  // ~1.5 MB: several chunks
  for (int k = 0; k < rows; ++k) {
    if (k == 20000) text += "#" + std::string(700000, 'x') + "\n";  // longer than a chunk
    const double y = 0.001 * k + 1.0 / 3.0;
    char line[96];
    std::snprintf(line, sizeof line, "%d,%d,%.17g\n", k, k >= 100 ? 1 : 0, y);
    text += line;
    expected.push_back(y);
  }
  text.pop_back();  // no newline after the last row
  const std::string path = writeTemp(uniqueName("ident_chunks"), text);
  const StepData d = readStepCsv(path);
  std::remove(path.c_str());
  ASSERT_EQ(d.size(), static_cast<std::size_t>(rows));
  for (int k = 0; k < rows; ++k) {
    ASSERT_EQ(d.t[static_cast<std::size_t>(k)], k) << k;
    ASSERT_EQ(d.y[static_cast<std::size_t>(k)], expected[static_cast<std::size_t>(k)]) << k;
  }
  EXPECT_EQ(locateStep(d).index, 100u);
}

// A bad cell past the first chunk is still reported with its own line number.
TEST(IdentStepCsv, BadCellBeyondTheFirstChunkNamesItsLine) {
  std::string text = "t,u,y\n";
  for (int k = 0; k < 50000; ++k)
    text += std::to_string(k) + ",1," + (k == 45000 ? "oops" : "2") + "\n";
  const std::string path = writeTemp(uniqueName("ident_chunk_bad"), text);
  const std::string msg = messageOf(path);
  std::remove(path.c_str());
  EXPECT_NE(msg.find(path + ":45002: column 'y': 'oops' is not a number"), std::string::npos)
      << msg;
}

}  // namespace
}  // namespace cmg::core
