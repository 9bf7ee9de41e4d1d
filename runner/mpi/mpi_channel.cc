#include "runner/mpi/mpi_channel.h"

#include <chrono>
#include <climits>
#include <thread>

namespace demcal::runner::mpi {

std::string mpi_error_text(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(code, text, &length) != MPI_SUCCESS) return "MPI error " + std::to_string(code);
  return std::string(text, static_cast<std::size_t>(length));
}

bool Channel::send(int rank, int tag, std::string bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    last_error_ = "message of " + std::to_string(bytes.size()) + " bytes is above MPI's limit of one message";
    return false;
  }
  Pending& p = pending_.emplace_back();
  p.bytes = std::move(bytes);
  const int rc = MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, rank, tag, MPI_COMM_WORLD,
                           &p.request);
  if (rc != MPI_SUCCESS) {
    last_error_ = "MPI_Isend to rank " + std::to_string(rank) + ": " + mpi_error_text(rc);
    pending_.pop_back();
    return false;
  }
  return true;
}

int Channel::progress() {
  for (auto it = pending_.begin(); it != pending_.end();) {
    int done = 0;
    const int rc = MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    // A failed send (its peer is gone) is finished as far as we are concerned.
    if (done != 0 || rc != MPI_SUCCESS) {
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  return static_cast<int>(pending_.size());
}

bool Channel::flush(double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (progress() > 0) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

std::optional<Channel::Message> Channel::receive(int source) {
  // Match what has arrived and start receiving it; a bounded number per call, so that a
  // flood from one rank cannot starve the caller.
  for (int matched = 0; matched < 64; ++matched) {
    int flag = 0;
    MPI_Message handle = MPI_MESSAGE_NULL;
    MPI_Status status;
    int rc = MPI_Improbe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &handle, &status);
    if (rc != MPI_SUCCESS) {
      last_error_ = "MPI_Improbe: " + mpi_error_text(rc);
      return std::nullopt;
    }
    if (flag == 0) break;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    Incoming& in = incoming_.emplace_back();
    in.message.source = status.MPI_SOURCE;
    in.message.tag = status.MPI_TAG;
    in.message.bytes.resize(static_cast<std::size_t>(count > 0 ? count : 0));
    rc = MPI_Imrecv(in.message.bytes.data(), count, MPI_BYTE, &handle, &in.request);
    if (rc != MPI_SUCCESS) {
      last_error_ = "MPI_Imrecv from rank " + std::to_string(in.message.source) + ": " + mpi_error_text(rc);
      incoming_.pop_back();
      return std::nullopt;
    }
  }
  // The first complete message whose source has no earlier one still arriving.
  std::set<int> waiting;
  for (auto it = incoming_.begin(); it != incoming_.end(); ++it) {
    if (source != MPI_ANY_SOURCE && it->message.source != source) continue;
    if (waiting.count(it->message.source) != 0) continue;
    int done = 0;
    const int rc = MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
    if (rc != MPI_SUCCESS) {
      // The sender is gone mid-message: drop it; the heartbeats tell the rank is lost.
      last_error_ = "MPI_Imrecv from rank " + std::to_string(it->message.source) + ": " + mpi_error_text(rc);
      incoming_.erase(it);
      return std::nullopt;
    }
    if (done == 0) {
      waiting.insert(it->message.source);
      continue;
    }
    Message m = std::move(it->message);
    incoming_.erase(it);
    return m;
  }
  return std::nullopt;
}

Channel::~Channel() {
  // A receive whose sender died never completes, and MPI may still own its buffer: leave
  // those buffers allocated until the process ends rather than free memory MPI could write.
  if (!incoming_.empty()) {
    static auto* orphans = new std::list<Incoming>;
    orphans->splice(orphans->end(), incoming_);
  }
}

}  // namespace demcal::runner::mpi
