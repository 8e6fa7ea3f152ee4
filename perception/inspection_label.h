// What an object is, and what an inspection answers: FAULTY, NON_FAULTY, or NA (the paper's
// third tag: the object cannot be assessed and goes to the operator). A plain type with no
// OpenCV, so the cell description (twin/cell_config.h) uses it for an object's true label and
// the inspection (perception/defect_inspector.h) for its answer.
#pragma once

#include <optional>
#include <string>

namespace conchrc::perception {

enum class InspectionLabel { kFaulty, kNonFaulty, kNa };

// How an object is inspected: by its QR tags (the paper's surrogate), or by its rendered surface.
enum class InspectionMode { kTag, kVisual };

// The answer's name in events and reports: "faulty", "non_faulty", "na".
std::string ToString(InspectionLabel label);

// The tag's payload and the cell file's spelling: "FAULTY", "NON_FAULTY", "NA".
std::string Payload(InspectionLabel label);

// The label a payload stands for: exactly "FAULTY", "NON_FAULTY" or "NA" (surrounding
// whitespace ignored); nullopt for any other payload (a foreign QR code in the scene).
std::optional<InspectionLabel> LabelFromPayload(const std::string& payload);

}  // namespace conchrc::perception
