# The default special SPM master of docs/CONVENTIONS.md (Saafi et al. 2020 for the
# architecture; the numbers are this project's design choice, see docs/CONVENTIONS.md).
# Copy this file to study another device: `spmtwin fkm --geometry my_master.yaml ...`.
# Every key is required. Angles: <name>_deg or <name>_rad. Lengths in metres.
alpha_deg: 40         # legs B, C first link: angle(Z1k, Z2k)
beta_deg: 85          # legs B, C second link: angle(Z2k, Z3k)
gamma_deg: 90         # platform cone: angle between each platform axis and Z_E
beta1_deg: 10         # base cone: angle between Z1k (k = B, C) and -Z
eta_B_deg: 25         # azimuth of the base axis Z1B
eta_C_deg: 155        # azimuth of the base axis Z1C
zeta_A_deg: 90        # azimuths of the platform axes in frame E
zeta_B_deg: -30
zeta_C_deg: 210
working_mode_B: -1    # sign((Z1B x Z2B) . Z3B)
working_mode_C: 1     # sign((Z1C x Z2C) . Z3C)
leg_A:                # the URU leg's planar chain (used by the MJCF model only)
  u_joint_depth_m: 0.08          # U-joint centre P2 = (0, 0, -depth) on Z1A
  platform_joint_radius_m: 0.10  # platform joint centre P4 = radius * Z5A
  link2_length_m: 0.09           # |P2 P3|
  link3_length_m: 0.09           # |P3 P4|
