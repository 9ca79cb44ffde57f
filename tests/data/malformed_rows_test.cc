// Bad input gives one-line DataErrors that name the file and the line (or the file alone).
#include <gtest/gtest.h>

#include "sage_core/data/data_error.h"
#include "sage_core/data/eth_ucy_reader.h"
#include "sage_core/data/sdd_box_sizes.h"
#include "sage_core/data/sdd_index.h"
#include "sage_core/data/sdd_reader.h"
#include "sage_core/data/text_table.h"
#include "tests/data/data_test_support.h"

namespace sage {
namespace {

using testing_support::DataErrorMessage;
using testing_support::ScratchDir;

constexpr const char* kSddHeader = "frame,track_id,x,y,label\n";

TEST(MalformedRows, EthUcyMissingColumnNamesFileAndLine) {
  ScratchDir dir;
  const std::string path = dir.Write("a.txt", "0.0\t1.0\t2.0\t3.0\n10.0\t1.0\t2.5\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(path); }),
            path + ":2: missing column: expected 4 columns, got 3");
}

TEST(MalformedRows, EthUcyExtraColumnIsAnError) {
  ScratchDir dir;
  const std::string path = dir.Write("a.txt", "0.0\t1.0\t2.0\t3.0\t4.0\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(path); }),
            path + ":1: extra column: expected 4 columns, got 5");
}

TEST(MalformedRows, EthUcyNonNumberNanAndInf) {
  ScratchDir dir;
  const std::string text = dir.Write("text.txt", "0.0\t1.0\t2.0\t3.0\n\n10.0\t1.0\tabc\t3.0\n");
  // The blank line 2 is skipped but still counted.
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(text); }),
            text + ":3: x is not a finite number: 'abc'");
  const std::string nan = dir.Write("nan.txt", "0.0\t1.0\t2.0\tnan\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(nan); }),
            nan + ":1: y is not a finite number: 'nan'");
  const std::string inf = dir.Write("inf.txt", "inf\t1.0\t2.0\t3.0\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(inf); }),
            inf + ":1: frame_id is not a finite number: 'inf'");
  const std::string junk = dir.Write("junk.txt", "0.0\t1.0\t2.0x\t3.0\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(junk); }),
            junk + ":1: x is not a finite number: '2.0x'");
}

TEST(MalformedRows, EthUcyIdMustBeIntegralAndFramesOnTheGrid) {
  ScratchDir dir;
  const std::string id = dir.Write("id.txt", "0.0\t1.5\t2.0\t3.0\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(id); }),
            id + ":1: ped_id is not an integer: '1.5'");
  const std::string frame = dir.Write("frame.txt", "0.0\t1.0\t2.0\t3.0\n15.0\t1.0\t2.0\t3.0\n");
  EXPECT_EQ(DataErrorMessage([&] { LoadEthUcyRecording(frame, "f"); }),
            frame + ":2: frame 15 is not a multiple of 10");
  const std::string duplicate =
      dir.Write("dup.txt", "0.0\t1.0\t2.0\t3.0\n0.0\t2.0\t2.0\t3.0\n0\t1\t5.0\t6.0\n");
  EXPECT_EQ(DataErrorMessage([&] { LoadEthUcyRecording(duplicate, "d"); }),
            duplicate + ":3: duplicate row for frame 0 and id 1 (first at line 1)");
}

TEST(MalformedRows, MissingFileNamesTheFile) {
  const std::string path = "/nonexistent/sage/biwi_eth.txt";
  EXPECT_EQ(DataErrorMessage([&] { ReadEthUcyRows(path); }), path + ": cannot open file: no such file");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(path); }), path + ": cannot open file: no such file");
  EXPECT_EQ(DataErrorMessage([&] { SddBoxSizes::Load(path); }), path + ": cannot open file: no such file");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddIndex(path); }), path + ": cannot open file: no such file");
}

TEST(MalformedRows, SddMissingColumnNonNumberAndUnknownLabel) {
  ScratchDir dir;
  const std::string missing =
      dir.Write("m_video0.csv", std::string(kSddHeader) + "0,1,2.0,3.0,Biker\n12,1,2.0,3.0\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(missing); }),
            missing + ":3: missing column: expected 5 columns, got 4");
  const std::string number =
      dir.Write("n_video0.csv", std::string(kSddHeader) + "0,1,x1,3.0,Biker\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(number); }),
            number + ":2: x is not a finite number: 'x1'");
  const std::string empty_field =
      dir.Write("e_video0.csv", std::string(kSddHeader) + "0,,1.0,3.0,Biker\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(empty_field); }),
            empty_field + ":2: track_id is not a finite number: ''");
  const std::string label =
      dir.Write("l_video0.csv", std::string(kSddHeader) + "0,1,1.0,3.0,Dog\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(label); }), label + ":2: unknown label 'Dog'");
  const std::string change =
      dir.Write("c_video0.csv", std::string(kSddHeader) + "0,1,1.0,3.0,Biker\n12,1,1.0,3.0,Car\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(change); }),
            change + ":3: track 1 changes label from 'Biker' (line 2) to 'Car'");
  const std::string header = dir.Write("h_video0.csv", "frame,id,x,y,label\n0,1,1,1,Car\n");
  EXPECT_EQ(DataErrorMessage([&] { ReadSddRows(header); }),
            header + ":1: header is not frame,track_id,x,y,label");
}

TEST(MalformedRows, SddFramesMustFitTheProtocol) {
  ScratchDir dir;
  const SddBoxSizes no_boxes;
  // Raw files are on the 12-frame grid; frame 10 belongs to the 3 fps release.
  const std::string raw = dir.Write(
      "r_video0.csv", std::string(kSddHeader) + "0,1,1.0,3.0,Biker\n10,1,1.0,3.0,Biker\n");
  EXPECT_EQ(DataErrorMessage([&] { LoadSddRecording(raw, "r", SddProtocol::kRaw, no_boxes); }),
            raw + ":3: frame 10 is not a multiple of 12");
  const std::string multiclass = dir.Write(
      "m_video0.csv", std::string(kSddHeader) + "0,1,1.0,3.0,Biker\n12,1,1.0,3.0,Biker\n");
  EXPECT_EQ(DataErrorMessage(
                [&] { LoadSddRecording(multiclass, "m", SddProtocol::kMulticlass, no_boxes); }),
            multiclass + ":3: frame is not a multiple of 10 (3 fps release)");
  const std::string name = dir.Write("no_video_number.csv", std::string(kSddHeader));
  EXPECT_EQ(DataErrorMessage([&] { LoadSddRecording(name, "n", SddProtocol::kRaw, no_boxes); }),
            name + ": SDD file name is not <scene>_video<N>.csv");
}

TEST(MalformedRows, CrLfLinesAndBlankLinesAreAccepted) {
  ScratchDir dir;
  const std::string path = dir.Write(
      "a_video3.csv", std::string("frame,track_id,x,y,label\r\n") + "0,4,50.0,100.0,Cart\r\n\r\n");
  const SddRows rows = ReadSddRows(path);
  ASSERT_EQ(rows.points.size(), 1u);
  EXPECT_EQ(rows.labels.at(4), "Cart");
  EXPECT_EQ(rows.points[0].line, 2u);
}

TEST(MalformedRows, MessagesAreOneLine) {
  ScratchDir dir;
  const std::string path = dir.Write("a.txt", "0.0\t1.0\t2.0\tabc\n");
  const std::string message = DataErrorMessage([&] { ReadEthUcyRows(path); });
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_FALSE(message.empty());
}

TEST(ParseFiniteNumber, AcceptsDecimalsRejectsEverythingElse) {
  double v = 0.0;
  EXPECT_TRUE(ParseFiniteNumber("780", &v));
  EXPECT_EQ(v, 780.0);
  EXPECT_TRUE(ParseFiniteNumber("780.0", &v));
  EXPECT_EQ(v, 780.0);
  EXPECT_TRUE(ParseFiniteNumber("-1.25e2", &v));
  EXPECT_EQ(v, -125.0);
  for (const char* bad : {"", " ", "1,5", "nan", "NaN", "inf", "-inf", "1e999", "0x", "1..2"}) {
    EXPECT_FALSE(ParseFiniteNumber(bad, &v)) << "'" << bad << "'";
  }
}

}  // namespace
}  // namespace sage
