#include "io/identified_file.h"

#include <cmath>

#include <fmt/format.h>

#include "io/input_error.h"
#include "io/yaml_fields.h"

namespace spmtwin::io {
namespace {

// joint_offsets_rad: reading = joint angle + offset.
void LoadOffsets(YamlMap& offsets, kin::JointCorrection& correction) {
  constexpr kin::Range kOffsetRad =
      kin::Range::Closed(-kMaxIdentifiedOffsetRad, kMaxIdentifiedOffsetRad);
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    const std::string column = kin::kMasterJointColumns[j];
    if (offsets.Has(column)) correction.offset_rad[j] = offsets.Number(column, kOffsetRad, "rad");
  }
  offsets.Finish();
}

// joint_harmonics_rad: reading += c cos(angle) + s sin(angle).
void LoadHarmonics(YamlMap& harmonics, kin::JointCorrection& correction) {
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    const std::string column = kin::kMasterJointColumns[j];
    if (!harmonics.Has(column)) continue;
    YamlMap h = harmonics.Map(column);
    correction.harmonic_cos_rad[j] = h.Number("cos", 0.0);
    correction.harmonic_sin_rad[j] = h.Number("sin", 0.0);
    if (!(std::hypot(correction.harmonic_cos_rad[j], correction.harmonic_sin_rad[j]) <=
          kMaxIdentifiedHarmonicRad))
      h.Fail("", fmt::format("a harmonic beyond {} rad is no encoder of this device",
                             kMaxIdentifiedHarmonicRad));
    h.Finish();
  }
  harmonics.Finish();
}

// joint_plays_rad: the play's full width between link and sensor.
void LoadPlays(YamlMap& plays, kin::JointCorrection& correction) {
  constexpr kin::Range kPlayRad = kin::Range::Closed(0.0, kMaxIdentifiedPlayRad);
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    const std::string column = kin::kMasterJointColumns[j];
    if (plays.Has(column)) correction.backlash_rad[j] = plays.Number(column, kPlayRad, "rad");
  }
  plays.Finish();
}

// leg_errors_rad: added to the nominal parameters of each leg.
void LoadLegErrors(YamlMap& legs, kin::AsBuiltErrors& errors) {
  for (const char* leg_name : {"A", "B", "C"}) {
    if (!legs.Has(leg_name)) continue;
    YamlMap leg = legs.Map(leg_name);
    const kin::Leg k = leg_name[0] == 'A'   ? kin::Leg::kA
                       : leg_name[0] == 'B' ? kin::Leg::kB
                                            : kin::Leg::kC;
    for (const kin::LegErrorAngle& angle : kin::kLegErrorAngles) {
      if (leg.Has(angle.name)) errors[k].*angle.field = leg.Number(angle.name);
    }
    leg.Finish();
  }
  legs.Finish();
}

}  // namespace

IdentifiedCalibration LoadIdentifiedCalibration(const std::string& path) {
  IdentifiedCalibration calibration;
  YamlMap file(LoadYamlFile(path), path, "");
  if (!file.Has("identified")) return calibration;
  calibration.present = true;
  YamlMap identified = file.Map("identified");
  if (identified.Has("joint_offsets_rad")) {
    YamlMap offsets = identified.Map("joint_offsets_rad");
    LoadOffsets(offsets, calibration.correction);
  }
  if (identified.Has("joint_harmonics_rad")) {
    YamlMap harmonics = identified.Map("joint_harmonics_rad");
    LoadHarmonics(harmonics, calibration.correction);
  }
  if (identified.Has("joint_plays_rad")) {
    YamlMap plays = identified.Map("joint_plays_rad");
    LoadPlays(plays, calibration.correction);
  }
  if (identified.Has("leg_errors_rad")) {
    YamlMap legs = identified.Map("leg_errors_rad");
    LoadLegErrors(legs, calibration.leg_errors);
  }
  identified.Allow("report");
  identified.Finish();
  return calibration;
}

kin::AsBuiltDevice IdentifiedDevice(const kin::MasterGeometry& nominal,
                                    const IdentifiedCalibration& calibration,
                                    const std::string& path) {
  try {
    return kin::AsBuiltDevice(nominal, calibration.leg_errors);
  } catch (const kin::GeometryError& error) {
    throw InputError(fmt::format("{}: identified: leg_errors_rad: {}", path, error.what()));
  }
}

std::string IdentifiedValueProblem(const kin::IdentificationResult& r) {
  const kin::JointCorrection& c = r.correction;
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    const std::string joint = kin::kMasterJointColumns[j];
    if (!(std::abs(c.offset_rad[j]) <= kMaxIdentifiedOffsetRad))
      return fmt::format("offset_{} = {:.4g} rad is beyond {} rad", joint, c.offset_rad[j],
                         kMaxIdentifiedOffsetRad);
    const double harmonic = std::hypot(c.harmonic_cos_rad[j], c.harmonic_sin_rad[j]);
    if (!(harmonic <= kMaxIdentifiedHarmonicRad))
      return fmt::format("harmonic_{} = {:.4g} rad is beyond {} rad", joint, harmonic,
                         kMaxIdentifiedHarmonicRad);
    if (!(c.backlash_rad[j] <= kMaxIdentifiedPlayRad))
      return fmt::format("backlash_{} = {:.4g} rad is beyond {} rad", joint, c.backlash_rad[j],
                         kMaxIdentifiedPlayRad);
  }
  return "";
}

namespace {

// The nominal device's keys, as a geometry file has them (in rad).
std::string NominalGeometryYaml(const kin::MasterGeometryParams& p) {
  std::string y =
      fmt::format("alpha_rad: {}\nbeta_rad: {}\ngamma_rad: {}\nbeta1_rad: {}\neta_B_rad: {}\n",
                  p.alpha, p.beta, p.gamma, p.beta1, p.eta_B);
  y += fmt::format("eta_C_rad: {}\nzeta_A_rad: {}\nzeta_B_rad: {}\nzeta_C_rad: {}\n", p.eta_C,
                   p.zeta_A, p.zeta_B, p.zeta_C);
  y += fmt::format("working_mode_B: {}\nworking_mode_C: {}\n", p.working_mode_B, p.working_mode_C);
  y += fmt::format(
      "leg_A:\n  u_joint_depth_m: {}\n  platform_joint_radius_m: {}\n  link2_length_m: {}\n"
      "  link3_length_m: {}\n",
      p.leg_A_chain.u_joint_depth_m, p.leg_A_chain.platform_joint_radius_m,
      p.leg_A_chain.link2_length_m, p.leg_A_chain.link3_length_m);
  return y;
}

// identified.joint_*_rad: the corrections of the joint readings ({} for none of a kind).
std::string JointCorrectionYaml(const kin::IdentificationResult& r) {
  std::string y = "  joint_offsets_rad:   # reading = joint angle + offset\n";
  bool any_offset = false;
  for (const kin::IdentifiedParameter& q : r.parameters) {
    if (q.name.rfind("offset_", 0) == 0 && q.observable) {
      y += fmt::format("    {}: {}\n", q.name.substr(7), q.value);
      any_offset = true;
    }
  }
  if (!any_offset) y += "    {}\n";
  y += "  joint_harmonics_rad: # reading += cos * cos(angle) + sin * sin(angle)\n";
  bool any_harmonic = false;
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    const double hc = r.correction.harmonic_cos_rad[j], hs = r.correction.harmonic_sin_rad[j];
    if (hc == 0.0 && hs == 0.0) continue;
    y += fmt::format("    {}: {{cos: {}, sin: {}}}\n", kin::kMasterJointColumns[j], hc, hs);
    any_harmonic = true;
  }
  if (!any_harmonic) y += "    {}\n";
  y += "  joint_plays_rad:     # the play between link and sensor, full width (read in the\n"
       "                       # direction the readings last moved)\n";
  bool any_play = false;
  for (std::size_t j = 0; j < kin::kMasterJointCount; ++j) {
    if (r.correction.backlash_rad[j] == 0.0) continue;
    y += fmt::format("    {}: {}\n", kin::kMasterJointColumns[j], r.correction.backlash_rad[j]);
    any_play = true;
  }
  if (!any_play) y += "    {}\n";
  return y;
}

// identified.leg_errors_rad.
std::string LegErrorsYaml(const kin::IdentificationResult& r) {
  std::string y = "  leg_errors_rad:      # added to the nominal parameters of that leg\n";
  bool any_leg = false;
  for (const char* leg : {"A", "B", "C"}) {
    std::string entries;
    for (const kin::IdentifiedParameter& q : r.parameters) {
      if (q.name.rfind(std::string(leg) + ".", 0) == 0 && (q.observable || q.from_prior))
        entries += fmt::format("      {}: {}\n", q.name.substr(2), q.value);
    }
    if (!entries.empty()) {
      y += fmt::format("    {}:\n{}", leg, entries);
      any_leg = true;
    }
  }
  if (!any_leg) y += "    {}\n";
  return y;
}

// identified.report: how well the identification is determined (read by no program).
std::string ReportYaml(const kin::IdentificationResult& r) {
  std::string y = fmt::format(
      "  report:\n    poses: {}\n    distinct_poses: {}\n    readings: {}\n"
      "    rms_weighted_residual: {}\n",
      r.poses, r.distinct_poses, r.residuals, r.rms_weighted_residual);
  y += fmt::format(
      "    data_rank: {}           # parameter directions the data determine (std <= {} rad)\n"
      "    condition_number: {:.4g}  # of the observable parameters' unit-norm columns\n",
      r.data_rank, kin::IdentificationOptions{}.max_observable_std_rad, r.condition_number);
  y += "    parameters:        # value and std in rad; unobservable: kept nominal (0), or\n"
       "                       # from_prior: held by the legs' tolerance\n";
  for (const kin::IdentifiedParameter& q : r.parameters) {
    if (q.observable) {
      y += fmt::format("      {}: {{value: {}, std: {}, observable: true}}\n", q.name, q.value,
                       q.std);
    } else if (q.from_prior) {
      y += fmt::format("      {}: {{value: {}, std: {}, observable: false, from_prior: true}}\n",
                       q.name, q.value, q.std);
    } else {
      y += fmt::format("      {}: {{observable: false}}\n", q.name);
    }
  }
  y += "    correlation:       # of the parameters with a value, in the order above\n";
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    y += "      - [";
    for (Eigen::Index c = 0; c < r.correlation.cols(); ++c)
      y += fmt::format("{}{:.4f}", c == 0 ? "" : ", ", r.correlation(i, c));
    y += "]\n";
  }
  return y;
}

}  // namespace

std::string IdentifiedGeometryYaml(const kin::MasterGeometryParams& p,
                                   const kin::IdentificationResult& r, const std::string& source) {
  std::string y = fmt::format(
      "# An identified geometry (spmtwin calibrate, from {}): the nominal device's keys, then\n"
      "# what the identification found. Any --geometry takes it; spmtwin fkm also corrects its\n"
      "# input readings with it and reads them through the identified legs. Angles in rad.\n",
      source);
  y += NominalGeometryYaml(p);
  y += "identified:\n";
  y += JointCorrectionYaml(r);
  y += LegErrorsYaml(r);
  y += ReportYaml(r);
  return y;
}

}  // namespace spmtwin::io
