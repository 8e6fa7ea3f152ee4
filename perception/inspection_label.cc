#include "perception/inspection_label.h"

namespace conchrc::perception {

std::string ToString(InspectionLabel label) {
  switch (label) {
    case InspectionLabel::kFaulty:
      return "faulty";
    case InspectionLabel::kNonFaulty:
      return "non_faulty";
    case InspectionLabel::kNa:
      return "na";
  }
  return "na";
}

std::string Payload(InspectionLabel label) {
  switch (label) {
    case InspectionLabel::kFaulty:
      return "FAULTY";
    case InspectionLabel::kNonFaulty:
      return "NON_FAULTY";
    case InspectionLabel::kNa:
      return "NA";
  }
  return "NA";
}

std::optional<InspectionLabel> LabelFromPayload(const std::string& payload) {
  const auto first = payload.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return std::nullopt;
  const auto last = payload.find_last_not_of(" \t\r\n");
  const std::string p = payload.substr(first, last - first + 1);
  for (const InspectionLabel label :
       {InspectionLabel::kFaulty, InspectionLabel::kNonFaulty, InspectionLabel::kNa}) {
    if (p == Payload(label)) return label;
  }
  return std::nullopt;
}

}  // namespace conchrc::perception
