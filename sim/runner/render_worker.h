// Rendering off the physics loop. At the tick an image is due, the loop only copies the state
// that drawing needs (positions, the hand's mocap pose: a few hundred bytes); one worker
// thread poses a scratch mjData from the copy and renders it, in order, while the simulation
// goes on. Snapshots and video frames share the worker.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>

namespace spmtwin::sim {

// What drawing a state needs.
struct DrawableState {
  double time_s = 0.0;
  std::vector<mjtNum> qpos, mocap_pos, mocap_quat;
};

DrawableState CopyDrawableState(const mjModel* model, const mjData* data);
// Puts `state` into `data` and computes what the renderer reads: the bodies', geoms' and
// sites' poses, the cameras and the lights (no contacts or constraints: those read the
// model's equality switches, which the loop may change while the worker draws).
void PoseForDrawing(const mjModel* model, const DrawableState& state, mjData* data);

class RenderWorker {
 public:
  RenderWorker() = default;
  ~RenderWorker();  // drops what is not drawn yet and stops the thread
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // The work on `state` of `model` (not owned: it must outlive the worker's tasks), once a
  // scratch mjData is posed from it, on the worker's thread. A task that throws stops the
  // worker: later tasks are dropped, Finish rethrows.
  using Task = std::function<void(const mjModel* model, const mjData* posed)>;
  void Submit(const mjModel* model, DrawableState state, Task task);
  // Waits until every task submitted has run; rethrows the first task's exception. While it
  // waits, `waiting` (when given) is called about every second with the tasks left.
  void Finish(const std::function<void(std::size_t left)>& waiting = {});
  // Drops the tasks not started and waits for the one running (a stopped run).
  void Abort();

  // CPU time the worker's thread spent on its tasks (s).
  double cpu_seconds() const;

 private:
  struct Job {
    const mjModel* model;
    DrawableState state;
    Task task;
  };
  void Run();

  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Job> jobs_;
  bool stopping_ = false, running_job_ = false;
  std::exception_ptr error_;
  double cpu_s_ = 0.0;
  std::thread thread_;  // started at the first task
};

}  // namespace spmtwin::sim
