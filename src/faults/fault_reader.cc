#include "src/faults/fault_reader.h"

#include <algorithm>
#include <string>

#include "src/world/yaml_reader.h"

namespace hoverguard {
namespace {

using namespace strict_yaml;

// Every parameter key any kind has (wind_mps and shape for gusts).
const std::vector<std::string> kAllKeys = {"start_s",     "duration_s",  "rate_hz",   "burst_s",
                                           "probability", "max_range_m", "latency_s", "wind_mps",
                                           "shape",       "loss_percent"};

// The keys a kind reads, with whether each must be given.
std::vector<std::pair<std::string, bool>> KindKeys(FaultKind kind) {
  switch (kind) {
    case FaultKind::kBlackout:
    case FaultKind::kFrozen:
      return {{"start_s", true}, {"duration_s", true}};
    case FaultKind::kDropoutBurst:
      return {{"start_s", true},
              {"duration_s", true},
              {"rate_hz", true},
              {"burst_s", true},
              {"probability", false}};
    case FaultKind::kSpurious:
      return {
          {"start_s", true}, {"duration_s", true}, {"probability", true}, {"max_range_m", false}};
    case FaultKind::kLatencySpike:
      return {{"start_s", true}, {"duration_s", true}, {"latency_s", true}, {"probability", false}};
    case FaultKind::kGust:
      return {{"start_s", true}, {"duration_s", true}, {"wind_mps", true}, {"shape", false}};
    case FaultKind::kThrustLoss:
      return {{"start_s", true}, {"duration_s", true}, {"loss_percent", true}};
  }
  return {};
}

FaultConfig ReadFault(const Context& ctx, const YAML::Node& node, const std::string& field) {
  if (!node.IsMap())
    ctx.FailValue(node, field, "expected a mapping with `kind` and its parameters");
  MapReader r(ctx, node, field);
  FaultConfig f;
  const auto kind = r.Take("kind");
  if (!kind) {
    ctx.Fail(node.Mark(), r.Field("kind"),
             r.Field("kind") +
                 ": missing (blackout, dropout_burst, spurious, frozen, "
                 "latency_spike, gust or thrust_loss)");
  }
  const std::string kind_text = String(ctx, *kind, r.Field("kind"));
  f.kind = ctx.Checked(*kind, [&] { return ParseFaultKind(r.Field("kind"), kind_text); });
  const std::vector<std::pair<std::string, bool>> keys = KindKeys(f.kind);
  for (const std::string& key : kAllKeys) {
    const auto it =
        std::find_if(keys.begin(), keys.end(), [&](const auto& k) { return k.first == key; });
    if (it == keys.end()) {
      if (const auto extra = r.Take(key)) {
        ctx.FailValue(*extra, r.Field(key),
                      std::string("not a parameter of kind ") + FaultKindName(f.kind));
      }
      continue;
    }
    if (it->second && !r.Has(key)) {
      ctx.Fail(node.Mark(), r.Field(key),
               r.Field(key) + ": missing (required for kind " + FaultKindName(f.kind) + ")");
    }
    if (key == "wind_mps") {
      f.wind_mps = Vector<3>(r, key, f.wind_mps);
    } else if (key == "shape") {
      const std::string shape = Choice(r, key, "step", {"step", "one_minus_cosine"});
      f.shape = shape == "step" ? GustShape::kStep : GustShape::kOneMinusCosine;
    } else {
      SetFaultField(&f, key, Number(r, key, FaultField(f, key, r.Field(key))), r.Field(key));
    }
  }
  r.Finish();
  ctx.Checked(node, [&] {
    f.Validate(field);
    return 0;
  });
  return f;
}

}  // namespace

void ReadFaults(MapReader& top, std::vector<FaultConfig>* faults) {
  const auto node = top.Take("faults");
  if (!node) return;
  const std::string field = top.Field("faults");
  if (!node->IsSequence()) {
    top.ctx().FailValue(*node, field, "expected a sequence of faults (each {kind, start_s, ...})");
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    faults->push_back(ReadFault(top.ctx(), (*node)[i], field + "[" + std::to_string(i) + "]"));
  }
}

void ReadFaultVariations(MapReader& batch, std::vector<FaultVariation>* variations) {
  const auto node = batch.Take("faults");
  if (!node) return;
  const std::string field = batch.Field("faults");
  if (!node->IsSequence() || node->size() == 0) {
    batch.ctx().FailValue(*node, field,
                          "expected a non-empty sequence of {fault, field, min, max}");
  }
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    const std::string item_field = field + "[" + std::to_string(i) + "]";
    if (!item.IsMap())
      batch.ctx().FailValue(item, item_field, "expected a mapping {fault, field, min, max}");
    MapReader r(batch.ctx(), item, item_field);
    FaultVariation v;
    for (const char* key : {"fault", "field", "min", "max"}) {
      if (!r.Has(key)) {
        batch.ctx().Fail(item.Mark(), r.Field(key), r.Field(key) + ": missing");
      }
    }
    v.fault = static_cast<int>(Integer(r, "fault", 0, 0, 1000000));
    v.field = String(r, "field", "");
    v.min = Number(r, "min", 0.0);
    v.max = Number(r, "max", 0.0);
    r.Finish();
    variations->push_back(v);
  }
}

}  // namespace hoverguard
