// Detection ranges (package addition to Eq. 5.5): class names through data/coco_classes.txt
// as the Python vocabulary resolves them, and the checks of the range table.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "active_object_search/mapping/detection_ranges.h"

namespace aos {
namespace mapping {
namespace {

const std::vector<ObjectClassName>& classes() {
  static const std::vector<ObjectClassName> c =
      readObjectClassNames(std::string(AOS_SOURCE_DIR) + "/data/coco_classes.txt");
  return c;
}

std::string error(const DetectionRangeTable& table) {
  ObjectMapperOptions o;
  try {
    setDetectionRanges(&o, table, classes());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DetectionRanges, NormalisedAsPython) {
  EXPECT_EQ(normaliseClassName("  Wine-Glass "), "wine_glass");
  EXPECT_EQ(normaliseClassName("cell_phone"), "cell_phone");
  EXPECT_EQ(normaliseClassName("hot  dog"), "hot_dog");
}

TEST(DetectionRanges, OfficialAndDarknetNamesGiveOneId) {
  ASSERT_EQ(classes().size(), 80u);
  // spoon: row 45 of the 80, after 20 unused rows (car ... parking meter, horse ... giraffe,
  // kite): object id 25
  EXPECT_EQ(objectClassId(classes(), "spoon"), 25);
  EXPECT_EQ(objectClassId(classes(), "person"), 0);
  EXPECT_EQ(objectClassId(classes(), "toothbrush"), 60);
  // official / darknet spellings (data/coco_classes.txt columns 1 and 3)
  EXPECT_EQ(objectClassId(classes(), "dining table"), 41);
  EXPECT_EQ(objectClassId(classes(), "diningtable"), 41);
  EXPECT_EQ(objectClassId(classes(), "Dining_Table"), 41);
  EXPECT_EQ(objectClassId(classes(), "couch"), 38);
  EXPECT_EQ(objectClassId(classes(), "sofa"), 38);
  EXPECT_EQ(objectClassId(classes(), "tv"), 43);
  EXPECT_EQ(objectClassId(classes(), "tvmonitor"), 43);
  EXPECT_EQ(objectClassId(classes(), "cell phone"), 48);
  EXPECT_EQ(objectClassId(classes(), "cell-phone"), 48);
  EXPECT_THROW(objectClassId(classes(), "spork"), std::invalid_argument);
  EXPECT_THROW(objectClassId(classes(), "car"), std::invalid_argument);  // not used
}

TEST(DetectionRanges, TableFillsTheOptions) {
  ObjectMapperOptions o;
  setDetectionRanges(&o,
                     {{"default", {{"near", 3.5}, {"far", 3.5}}},
                      {"spoon", {{"near", 0.6}, {"far", 1.4}}},
                      {"Cell-Phone", {{"near", 1.2}, {"far", 2.5}}}},
                     classes());
  EXPECT_DOUBLE_EQ(o.detection_near[25], 0.6);
  EXPECT_DOUBLE_EQ(o.detection_far[25], 1.4);
  EXPECT_DOUBLE_EQ(o.detection_near[48], 1.2);
  EXPECT_DOUBLE_EQ(o.detection_far[48], 2.5);
  EXPECT_DOUBLE_EQ(o.detection_near[41], 3.5);  // dining table: default
  EXPECT_DOUBLE_EQ(o.detection_far[0], 3.5);
  // without `default` the unlisted classes keep +infinity (the thesis' Eq. 5.5)
  ObjectMapperOptions p;
  setDetectionRanges(&p, {{"fork", {{"near", 0.5}, {"far", 1.2}}}}, classes());
  EXPECT_DOUBLE_EQ(p.detection_far[23], 1.2);
  EXPECT_EQ(p.detection_far[25], std::numeric_limits<double>::infinity());
}

TEST(DetectionRanges, BadEntriesNameTheParameter) {
  const std::string unknown = error({{"spork", {{"near", 0.5}, {"far", 1.0}}}});
  EXPECT_NE(unknown.find("detection_ranges/spork"), std::string::npos) << unknown;
  const std::string reversed = error({{"spoon", {{"near", 1.4}, {"far", 0.6}}}});
  EXPECT_NE(reversed.find("detection_ranges/spoon"), std::string::npos) << reversed;
  EXPECT_NE(error({{"spoon", {{"near", 0.6}}}}).find("missing far"), std::string::npos);
  EXPECT_NE(error({{"spoon", {{"near", 0.6}, {"far", 1.4}, {"farr", 2.0}}}}).find("farr"),
            std::string::npos);
  EXPECT_NE(error({{"default", {{"near", -1.0}, {"far", 3.5}}}}).find("detection_ranges/default"),
            std::string::npos);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NE(error({{"spoon", {{"near", 0.6}, {"far", inf}}}}).find("finite"), std::string::npos);
  EXPECT_EQ(error({{"spoon", {{"near", 1.0}, {"far", 1.0}}}}), "");  // a step is allowed
  // a failed table leaves the options as they were
  ObjectMapperOptions o;
  EXPECT_THROW(setDetectionRanges(&o,
                                  {{"default", {{"near", 1.0}, {"far", 2.0}}},
                                   {"spork", {{"near", 0.5}, {"far", 1.0}}}},
                                  classes()),
               std::invalid_argument);
  EXPECT_EQ(o.detection_far[0], inf);
}

TEST(DetectionRanges, FlowMapping) {
  const auto m = parseFlowMapping(" {near: 0.6, far: 1.4} ", "detection_ranges/spoon");
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.at("near"), 0.6);
  EXPECT_DOUBLE_EQ(m.at("far"), 1.4);
  EXPECT_THROW(parseFlowMapping("0.6", "x"), std::invalid_argument);
  EXPECT_THROW(parseFlowMapping("{near: a, far: 1}", "x"), std::invalid_argument);
  EXPECT_THROW(parseFlowMapping("{near 0.6}", "x"), std::invalid_argument);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
