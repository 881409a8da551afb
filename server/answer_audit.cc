#include "answer_audit.h"

#include <cmath>

#include <fmt/format.h>
#include <google/protobuf/descriptor.h>

namespace geodesic::server {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

bool Allowed(const Message& parent, const FieldDescriptor& field, double value) {
  const std::string& type = parent.GetDescriptor()->full_name();
  // Unbounded joints: ±Infinity limits (never NaN), as the proto says.
  if (type == "geodesic.v1.Joint" || type == "geodesic.v1.JointLimits") {
    if (field.name() == "lower") return std::isinf(value) && value < 0;
    if (field.name() == "upper" || field.name() == "max_velocity" ||
        field.name() == "max_acceleration" || field.name() == "max_jerk") {
      return std::isinf(value) && value > 0;
    }
    return false;
  }
  // The search report: no bound (NaN) or every image searched (+Infinity); an unverified
  // geodesic has no residual (NaN).
  if (type == "geodesic.v1.SearchReport") {
    return field.name() == "missed_lower_bound" && (std::isnan(value) || value > 0);
  }
  if (type == "geodesic.v1.FoundGeodesic") {
    return field.name() == "endpoint_residual" && std::isnan(value);
  }
  if (type == "geodesic.v1.BatchItem") {
    return field.name() == "endpoint_residual" && std::isnan(value);
  }
  if (type == "geodesic.v1.PinvBaseline") {
    // No end distance unless the pseudo-inverse baseline reached s = 1.
    const FieldDescriptor* outcome = parent.GetDescriptor()->FindFieldByName("outcome");
    const int out = parent.GetReflection()->GetEnumValue(parent, outcome);
    return field.name() == "end_distance" && std::isnan(value) && out != 1 /*COMPLETED*/;
  }
  if (type != "geodesic.v1.TwoPointSummary" || !std::isnan(value)) return false;
  if (field.name() == "discretization_error") return true;
  if (field.name() == "endpoint_residual") {
    // NaN when the polish did not run, or when it was stopped (the outcome then says so).
    const FieldDescriptor* polished = parent.GetDescriptor()->FindFieldByName("polished");
    const FieldDescriptor* outcome = parent.GetDescriptor()->FindFieldByName("outcome");
    const bool ran = parent.GetReflection()->GetBool(parent, polished);
    const int out = parent.GetReflection()->GetEnumValue(parent, outcome);
    return !ran || out == 4 /*CANCELLED*/ || out == 5 /*DEADLINE_EXCEEDED*/;
  }
  return false;
}

std::optional<std::string> Walk(const Message& m, const std::string& path) {
  const google::protobuf::Reflection* r = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  r->ListFields(m, &fields);
  for (const FieldDescriptor* f : fields) {
    const std::string name = path.empty() ? f->name() : path + "." + f->name();
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(m, f); ++i) {
          const double v = r->GetRepeatedDouble(m, f, i);
          if (!std::isfinite(v) && !Allowed(m, *f, v))
            return fmt::format("{}[{}] = {}", name, i, v);
        }
      } else {
        const double v = r->GetDouble(m, f);
        if (!std::isfinite(v) && !Allowed(m, *f, v)) return fmt::format("{} = {}", name, v);
      }
    } else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (f->is_repeated()) {
        for (int i = 0; i < r->FieldSize(m, f); ++i) {
          if (auto bad = Walk(r->GetRepeatedMessage(m, f, i), fmt::format("{}[{}]", name, i))) {
            return bad;
          }
        }
      } else if (auto bad = Walk(r->GetMessage(m, f), name)) {
        return bad;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> FindUndocumentedNonFinite(const google::protobuf::Message& message) {
  return Walk(message, "");
}

}  // namespace geodesic::server
