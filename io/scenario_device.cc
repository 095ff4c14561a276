// The scenario's simulated hardware: the `device` section (the master's model generated from
// the geometry, as built or drawn from tolerances) and the `tissue` section.
#include <fmt/format.h>

#include "io/as_built_file.h"
#include "io/scenario_sections.h"

namespace spmtwin::io {
namespace {

// device.tolerances: the std of each manufacturing error, a device drawn per seed.
kin::AsBuiltTolerances LoadTolerances(YamlMap& t) {
  kin::AsBuiltTolerances tolerances;
  tolerances.angle_std_rad = t.Angle("link_angle_std", ClosedDeg(0.0, 1.0), 0.0);
  tolerances.axis_offset_std_m =
      t.Number("axis_offset_std_m", kin::Range::Closed(0.0, 5e-4), 0.0, "m");
  tolerances.leg_A_length_std_m =
      t.Number("leg_A_length_std_m", kin::Range::Closed(0.0, 1e-3), 0.0, "m");
  t.Finish();
  return tolerances;
}

}  // namespace

DeviceSpec LoadDevice(YamlMap& map, const std::string& scenario_path,
                      const kin::MasterGeometry& nominal) {
  DeviceSpec spec;
  spec.enabled = true;
  const std::string model = map.String("model", "master");
  if (model != "master" && model != "master_pinned")
    map.Fail("model", fmt::format("unknown model '{}' (master or master_pinned)", model));
  spec.pinned = model == "master_pinned";
  spec.pin_stiffness_Nm_per_rad =
      map.Number("pin_stiffness_Nm_per_rad", kin::Range::Closed(0.0, 1e6), 0.0, "N m/rad");
  if (spec.pin_stiffness_Nm_per_rad > 0.0 && !spec.pinned)
    map.Fail("pin_stiffness_Nm_per_rad", "the pin seals Z5A in the master_pinned model only");
  if (map.Has("file")) {
    for (const char* other : {"as_built", "tolerances", "seed"}) {
      if (map.Has(other))
        map.Fail(other, "the device file gives the whole device: its errors and its seed");
    }
    spec.device_file_path = RequireExistingFile(map, "file", scenario_path);
  }
  if (map.Has("as_built")) {
    spec.as_built_path = RequireExistingFile(map, "as_built", scenario_path);
    spec.errors = LoadAsBuiltDevice(spec.as_built_path, nominal).errors();
  }
  if (map.Has("tolerances")) {
    if (map.Has("as_built"))
      map.Fail("tolerances", "give an `as_built` file or `tolerances`, not both");
    YamlMap t = map.Map("tolerances");
    spec.tolerances = LoadTolerances(t);
  } else {
    map.Allow("tolerances");
  }
  spec.seed_given = map.Has("seed");
  spec.seed = map.Seed("seed", 1);
  map.Finish();
  return spec;
}

TissueSpec LoadTissue(YamlMap& tissue) {
  TissueSpec spec;
  spec.enabled = true;
  spec.stiffness_N_per_m = tissue.Number("stiffness_N_per_m", kin::Range::AboveUpTo(0.0, 1e6),
                                         spec.stiffness_N_per_m, "N/m");
  spec.damping_Ns_per_m = tissue.Number("damping_Ns_per_m", kin::Range::Closed(0.0, 1e4),
                                        spec.damping_Ns_per_m, "N s/m");
  tissue.Finish();
  return spec;
}

}  // namespace spmtwin::io
