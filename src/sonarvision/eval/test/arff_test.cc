#include "sonarvision/eval/arff.h"

#include <gtest/gtest.h>

#include "sonarvision/core/error.h"
#include "sonarvision/core/test/expect_error.h"

namespace sv {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseArff(text, "d.arff");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kArff = R"(% a comment
@relation 'shapes data'
@attribute width numeric
@attribute 'row diff' REAL
@attribute class {triangle, 'rect angle'}

@data
1.5, -2, triangle
?, 3e2, 'rect angle' % trailing comment
0,0,triangle,{0.5}
)";

TEST(Arff, ReadsWekasDialect) {
  const Dataset d = ParseArff(kArff, "d.arff");
  EXPECT_EQ(d.relation, "shapes data");
  ASSERT_EQ(d.attributes.size(), 3u);
  EXPECT_EQ(d.attributes[1].name, "row diff");
  EXPECT_TRUE(d.attributes[2].nominal);
  EXPECT_EQ(d.attributes[2].values[1], "rect angle");
  EXPECT_EQ(d.class_index, 2);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_TRUE(Dataset::IsMissing(d.rows[1][0]));
  EXPECT_DOUBLE_EQ(d.rows[1][1], 300.0);
  EXPECT_DOUBLE_EQ(d.rows[1][2], 1.0);
  EXPECT_DOUBLE_EQ(d.weights[2], 0.5);
}

TEST(Arff, WriteReadsBackExactly) {
  Dataset d = ParseArff(kArff, "d.arff");
  d.rows[0][0] = 0.1 + 0.2;  // a double that needs all its digits
  const Dataset back = ParseArff(ToArff(d), "back.arff");
  EXPECT_EQ(back.relation, d.relation);
  ASSERT_EQ(back.size(), d.size());
  for (std::size_t r = 0; r < d.size(); ++r) {
    for (std::size_t c = 0; c < 3; ++c) {
      if (Dataset::IsMissing(d.rows[r][c])) {
        EXPECT_TRUE(Dataset::IsMissing(back.rows[r][c]));
      } else {
        EXPECT_EQ(back.rows[r][c], d.rows[r][c]);
      }
    }
  }
  EXPECT_EQ(back.weights, d.weights);
}

TEST(Arff, ErrorsNameTheLine) {
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n@data\n1\nx\n"),
            "d.arff:5: attribute 'a': 'x' is not a number");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n@attribute c {p,q}\n@data\n1,r\n"),
            "d.arff:5: attribute 'c': 'r' is not one of its values");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n@data\n1,2\n"),
            "d.arff:4: expected 1 values, got 2");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n@data\n{0 1}\n"),
            "d.arff:4: sparse rows are not supported");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute s string\n@data\n"),
            "d.arff:2: attribute 's': type string is not supported");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n"), "d.arff: no @data section");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a numeric\n@data\nnan\n"),
            "d.arff:4: attribute 'a': 'nan' is not a number");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a {x,'y\n"), "d.arff:2: attribute 'a': missing '}'");
  EXPECT_EQ(ErrorOf("@relation r\n@attribute a {x,y}\n@data\n'x\n"),
            "d.arff:4: unterminated quote");
}

TEST(Csv, InfersTypes) {
  const Dataset d = ParseCsv("w,h,shape\n1,2,tri\n3,?,rect\n,4,tri\n", "s.csv");
  EXPECT_FALSE(d.attributes[0].nominal);
  EXPECT_TRUE(d.attributes[2].nominal);
  EXPECT_EQ(d.attributes[2].values, (std::vector<std::string>{"tri", "rect"}));
  EXPECT_TRUE(Dataset::IsMissing(d.rows[1][1]));
  EXPECT_TRUE(Dataset::IsMissing(d.rows[2][0]));
  EXPECT_THROW_WITH(ParseCsv("a,b\n1\n", "s.csv"), InputError, "s.csv:2: expected 2 values, got 1");
  // A header that ToArff could not write back: an unnamed or a repeated column.
  EXPECT_THROW_WITH(ParseCsv("\n a,,c\n1,2,3\n", "s.csv"), InputError,
                    "s.csv:2: column 2: empty name");
  EXPECT_THROW_WITH(ParseCsv("a,b,a\n1,2,3\n", "s.csv"), InputError,
                    "s.csv:1: column 3: duplicate name 'a'");
}

}  // namespace
}  // namespace sv
