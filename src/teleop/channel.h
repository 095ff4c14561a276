// What crosses the tele-operation channel at every tick, each way (delayed by a DelayLine).
#pragma once

#include "src/teleop/engagement.h"
#include "src/teleop/rcm_vector.h"

namespace spmtwin::kin {

// Master to slave: the master's pose and buttons, and its port's energy.
struct MasterToSlave {
  MasterState state;
  double in_J = 0.0;    // the master port's IN energy, in the slave's units
  RcmVector wave_echo;  // wave variables: the v_m the master had received
};

// Slave to master: the environment's effort on the instrument and the slave port's energy.
struct SlaveToMaster {
  RcmVector effort;   // moment about the RCM (S frame, N m), axial force (N, + into the patient)
  double in_J = 0.0;  // the slave port's IN energy
  RcmVector wave;     // wave variables: v_s
};

}  // namespace spmtwin::kin
