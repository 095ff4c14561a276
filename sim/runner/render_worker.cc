#include "sim/runner/render_worker.h"

#include <chrono>
#include <stdexcept>

#include "io/cpu_time.h"

namespace spmtwin::sim {

DrawableState CopyDrawableState(const mjModel* model, const mjData* data) {
  DrawableState state;
  state.time_s = data->time;
  state.qpos.assign(data->qpos, data->qpos + model->nq);
  state.mocap_pos.assign(data->mocap_pos, data->mocap_pos + 3 * model->nmocap);
  state.mocap_quat.assign(data->mocap_quat, data->mocap_quat + 4 * model->nmocap);
  return state;
}

void PoseForDrawing(const mjModel* model, const DrawableState& state, mjData* data) {
  data->time = state.time_s;
  mju_copy(data->qpos, state.qpos.data(), model->nq);
  mju_copy(data->mocap_pos, state.mocap_pos.data(), 3 * model->nmocap);
  mju_copy(data->mocap_quat, state.mocap_quat.data(), 4 * model->nmocap);
  mj_kinematics(model, data);
  mj_comPos(model, data);
  mj_camlight(model, data);
  mj_tendon(model, data);
}

RenderWorker::~RenderWorker() { Abort(); }

void RenderWorker::Submit(const mjModel* model, DrawableState state, Task task) {
  std::lock_guard lock(mutex_);
  if (error_ || stopping_) return;  // the worker has failed (Finish says why) or stopped
  jobs_.push_back({model, std::move(state), std::move(task)});
  if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
  wake_.notify_one();
}

void RenderWorker::Finish(const std::function<void(std::size_t left)>& waiting) {
  std::unique_lock lock(mutex_);
  const auto done = [this] { return (jobs_.empty() && !running_job_) || error_; };
  while (!idle_.wait_for(lock, std::chrono::seconds(1), done)) {
    if (!waiting) continue;
    const std::size_t left = jobs_.size() + (running_job_ ? 1 : 0);
    lock.unlock();
    waiting(left);
    lock.lock();
  }
  if (error_) std::rethrow_exception(error_);
}

void RenderWorker::Abort() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    jobs_.clear();
    wake_.notify_one();
  }
  if (thread_.joinable()) thread_.join();
}

double RenderWorker::cpu_seconds() const {
  std::lock_guard lock(mutex_);
  return cpu_s_;
}

void RenderWorker::Run() {
  std::unique_ptr<mjData, decltype(&mj_deleteData)> scratch(nullptr, mj_deleteData);
  const mjModel* scratch_model = nullptr;
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
    if (stopping_) break;
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    running_job_ = true;
    lock.unlock();
    const double start_cpu_s = io::ThreadCpuSeconds();
    std::exception_ptr error;
    try {
      if (job.model != scratch_model) {
        scratch.reset(mj_makeData(job.model));
        scratch_model = job.model;
      }
      if (!scratch) throw std::runtime_error("cannot allocate MuJoCo data for rendering");
      PoseForDrawing(job.model, job.state, scratch.get());
      job.task(job.model, scratch.get());
    } catch (...) {
      error = std::current_exception();
    }
    const double seconds = io::ThreadCpuSeconds() - start_cpu_s;
    lock.lock();
    cpu_s_ += seconds;
    running_job_ = false;
    if (error && !error_) {
      error_ = error;
      jobs_.clear();
    }
    if (jobs_.empty() || error_) idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace spmtwin::sim
