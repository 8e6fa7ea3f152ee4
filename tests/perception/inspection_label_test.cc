#include "perception/inspection_label.h"

#include <gtest/gtest.h>

namespace conchrc::perception {
namespace {

TEST(InspectionLabel, EveryLabelsPayloadReadsBackAsItself) {
  for (const InspectionLabel label :
       {InspectionLabel::kFaulty, InspectionLabel::kNonFaulty, InspectionLabel::kNa}) {
    EXPECT_EQ(LabelFromPayload(Payload(label)), label) << Payload(label);
    EXPECT_EQ(LabelFromPayload("  " + Payload(label) + "\n"), label);
  }
  EXPECT_EQ(Payload(InspectionLabel::kNonFaulty), "NON_FAULTY");
  EXPECT_EQ(ToString(InspectionLabel::kNonFaulty), "non_faulty");
}

TEST(InspectionLabel, AForeignPayloadIsNoLabel) {
  for (const char* payload : {"", "  ", "faulty", "FAULTY!", "NON FAULTY", "http://example.org"}) {
    EXPECT_FALSE(LabelFromPayload(payload).has_value()) << payload;
  }
}

}  // namespace
}  // namespace conchrc::perception
