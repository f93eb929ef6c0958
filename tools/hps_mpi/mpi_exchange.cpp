#include "tools/hps_mpi/mpi_exchange.hpp"

#include <chrono>
#include <climits>
#include <stdexcept>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>

#include "hps/log.hpp"

namespace hps::mpi {
namespace {

enum Tag : int { kAsk = 1, kGive = 2, kBlock = 3 };

// How long a rank waiting for a message sleeps between polls: short beside
// a block (milliseconds to seconds of closed loops), long enough that the
// waiting costs no measurable CPU.
constexpr auto kPoll = std::chrono::microseconds(100);

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + call + " failed");
}

}  // namespace

MpiExchange::MpiExchange(MPI_Comm comm, bool& open) : comm_(comm), open_(open) {
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &ranks_), "MPI_Comm_size");
  open_ = true;
}

MpiExchange::~MpiExchange() {
  stop_ = true;
  if (server_.joinable()) server_.join();
}

void MpiExchange::start(const uq::StudyState& study) {
  study_ = study;
  study_.tree = uq::BlockTree();
  if (rank_ != 0) return;
  order_ = uq::BlockOrder(study.block_count);
  next_ = 0;
  if (ranks_ > 1) server_ = std::thread([this] { serve(); });
}

std::int64_t MpiExchange::take_block() { return next_ < order_.block_count() ? next_++ : -1; }

void MpiExchange::wait(MPI_Request& request) {
  for (;;) {
    int done = 0;
    check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    std::this_thread::sleep_for(kPoll);
  }
}

std::int64_t MpiExchange::next_block() {
  if (rank_ == 0) {
    const std::lock_guard lock(mutex_);
    return error_ ? -1 : take_block();  // a failed server: stop, finish() says why
  }
  const std::lock_guard lock(mpi_);
  if (none_left_) return -1;
  const auto start = std::chrono::steady_clock::now();
  check(MPI_Send(nullptr, 0, MPI_BYTE, 0, kAsk, comm_), "MPI_Send");
  std::int64_t block = -1;
  MPI_Request request;
  check(MPI_Irecv(&block, 1, MPI_INT64_T, 0, kGive, comm_, &request), "MPI_Irecv");
  wait(request);
  none_left_ = block < 0;
  ++requests_;
  request_seconds_ += seconds_since(start);
  return block;
}

void MpiExchange::block_done(std::int64_t block, uq::BlockState&& state) {
  if (rank_ == 0) {
    const std::lock_guard lock(mutex_);
    local_samples_ += state.samples;
    order_.add(block, std::move(state));
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  uq::StudyState one = study_;
  one.first_block = block;
  one.end_block = block + 1;
  one.tree = uq::BlockTree(block);
  one.tree.push({0, block, std::move(state)});
  const std::string bytes = uq::encode_state(one);
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error("block " + std::to_string(block) + " is " + std::to_string(bytes.size()) +
                             " bytes, more than one MPI message holds (use a smaller --block-samples)");
  }
  const std::lock_guard lock(mpi_);
  MPI_Request request;
  check(MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kBlock, comm_, &request), "MPI_Isend");
  wait(request);
  ++blocks_;
  bytes_ += static_cast<std::int64_t>(bytes.size());
  block_seconds_ += seconds_since(start);
}

std::int64_t MpiExchange::samples_elsewhere() const {
  const std::lock_guard lock(mutex_);
  return order_.samples_in() - local_samples_;
}

void MpiExchange::receive_block(int source, int bytes) {
  const auto start = std::chrono::steady_clock::now();
  std::string data(static_cast<std::size_t>(bytes), '\0');
  check(MPI_Recv(data.data(), bytes, MPI_BYTE, source, kBlock, comm_, MPI_STATUS_IGNORE), "MPI_Recv");
  const std::string from = "rank " + std::to_string(source);
  uq::StudyState one = uq::decode_state(data, "the block from " + from);
  if (const std::string diff = uq::identity_difference(study_.identity, one.identity); !diff.empty()) {
    throw std::invalid_argument(from + " runs another study than rank 0; differs: " + diff);
  }
  const std::vector<uq::BlockNode>& nodes = one.tree.nodes();
  if (one.block_count != study_.block_count || one.quantities != study_.quantities ||
      one.instants != study_.instants || one.end_block != one.first_block + 1 || nodes.size() != 1 ||
      nodes[0].level != 0) {
    throw std::invalid_argument(from + " sent something else than one block of this study");
  }
  const std::lock_guard lock(mutex_);
  std::vector<uq::BlockNode> taken = std::move(one.tree).take_nodes();
  order_.add(taken[0].first, std::move(taken[0].state));
  ++blocks_;
  bytes_ += bytes;
  block_seconds_ += seconds_since(start);
}

void MpiExchange::serve() {
  try {
    int told_none_left = 0;
    for (;;) {
      {
        const std::lock_guard lock(mutex_);
        if (order_.complete() && told_none_left == ranks_ - 1) return;
      }
      if (stop_) return;
      int flag = 0;
      MPI_Status status;
      check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, comm_, &flag, &status), "MPI_Iprobe");
      if (!flag) {
        std::this_thread::sleep_for(kPoll);
        continue;
      }
      if (status.MPI_TAG == kAsk) {
        check(MPI_Recv(nullptr, 0, MPI_BYTE, status.MPI_SOURCE, kAsk, comm_, MPI_STATUS_IGNORE), "MPI_Recv");
        std::int64_t block = -1;
        {
          const std::lock_guard lock(mutex_);
          block = take_block();
        }
        if (block < 0) ++told_none_left;
        check(MPI_Send(&block, 1, MPI_INT64_T, status.MPI_SOURCE, kGive, comm_), "MPI_Send");
      } else if (status.MPI_TAG == kBlock) {
        int bytes = 0;
        check(MPI_Get_count(&status, MPI_BYTE, &bytes), "MPI_Get_count");
        receive_block(status.MPI_SOURCE, bytes);
      } else {
        throw std::runtime_error("rank " + std::to_string(status.MPI_SOURCE) + " sent a message of unknown tag " +
                                 std::to_string(status.MPI_TAG));
      }
    }
  } catch (...) {
    const std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
}

std::optional<uq::BlockTree> MpiExchange::finish() {
  const auto per = [](double seconds, std::int64_t n) { return n > 0 ? 1e6 * seconds / static_cast<double>(n) : 0.0; };
  if (rank_ != 0) {
    engine_log()->info("mpi rank {}: sent {} blocks, {} bytes ({:.1f} us a block to encode and send); {} requests "
                       "answered in {:.1f} us each",
                       rank_, blocks_, bytes_, per(block_seconds_, blocks_), requests_, per(request_seconds_, requests_));
    open_ = false;
    return std::nullopt;
  }
  if (server_.joinable()) server_.join();
  if (error_) std::rethrow_exception(error_);
  engine_log()->info("mpi rank 0: received {} of {} blocks, {} bytes ({:.1f} us a block to receive, check and fold)",
                     blocks_, order_.block_count(), bytes_, per(block_seconds_, blocks_));
  uq::BlockTree tree = std::move(order_).take_tree();
  open_ = false;
  return tree;
}

}  // namespace hps::mpi
