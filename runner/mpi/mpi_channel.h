#pragma once
// Non-blocking byte messages over MPI_COMM_WORLD for one thread: sends keep their bytes until
// MPI is done with them, and receiving never waits. Neither side of demcal ever blocks in MPI
// on a peer, so a peer that died cannot hang it: liveness is decided by heartbeats above this.
// That includes a peer that dies halfway through sending a large message (a point's series go
// by rendezvous): a blocking receive of a matched message would wait for the rest forever, so
// a matched message is received with MPI_Imrecv and handed out only once it is complete.
#include <mpi.h>

#include <list>
#include <optional>
#include <set>
#include <string>

namespace demcal::runner::mpi {

class Channel {
 public:
  Channel() = default;
  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  // Starts sending `bytes` to `rank` under `tag`; false (with last_error()) when MPI refuses
  // or the message is above MPI's int count.
  bool send(int rank, int tag, std::string bytes);
  // Retires the sends MPI has finished with; returns how many are still in flight.
  int progress();
  // Waits up to timeout_s for every send to finish; false if some did not.
  bool flush(double timeout_s);

  struct Message {
    int source = 0;
    int tag = 0;
    std::string bytes;
  };
  // A message that has arrived whole (from `source`, or any rank), if one has; never waits for
  // one. Messages of one source come out in the order they were sent.
  std::optional<Message> receive(int source = MPI_ANY_SOURCE);
  ~Channel();

  [[nodiscard]] const std::string& last_error() const { return last_error_; }

 private:
  struct Pending {
    MPI_Request request = MPI_REQUEST_NULL;
    std::string bytes;  // a list element: its buffer does not move while MPI reads it
  };
  std::list<Pending> pending_;
  struct Incoming {
    MPI_Request request = MPI_REQUEST_NULL;
    Message message;  // a list element: its buffer does not move while MPI writes it
  };
  std::list<Incoming> incoming_;  // matched, in matching order, not yet handed out
  std::string last_error_;
};

// MPI's text for an error code.
std::string mpi_error_text(int code);

}  // namespace demcal::runner::mpi
