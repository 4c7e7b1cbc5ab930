// A small R700 IoT-interface emulator on 127.0.0.1 (POSIX sockets), for tests, benchmarks and
// demos: HTTP basic auth (401 otherwise), PUT/POST of the preset endpoints, POST /profiles/stop,
// GET /api/v1/status, and GET /api/v1/data/stream answered with a chunked NDJSON body produced by a
// generator (which can send bursts, malformed lines, drop the connection mid-line, or hold it
// with keep-alives). One thread per connection; all methods are thread-safe.
#ifndef MONITOR_RFID_READER_READER_EMULATOR_H_
#define MONITOR_RFID_READER_READER_EMULATOR_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace monitor_rfid_reader {

struct EmulatorAction {
  enum class Kind {
    kSend,  // send `data` as one chunk, then ask again
    kDrop,  // close the connection abruptly (no terminating chunk): a network loss
    kEnd,   // end the response properly
    kHold,  // keep the connection open with keep-alives until the client leaves
  };
  Kind kind = Kind::kHold;
  std::string data;
};

// One NDJSON tag inventory event line (with its '\n'), fields in the reader's units.
std::string MakeTagEventLine(const std::string& epc_hex, int antenna_port, int peak_rssi_cdbm,
                             int frequency_khz, double phase_deg, std::int64_t last_seen_us,
                             std::int64_t sent_us);

class ReaderEmulator {
 public:
  struct Options {
    std::string username = "root";
    std::string password = "impinj";
    int port = 0;              // 0: any free port
    double keep_alive_s = 30;  // keep-alive period while holding a stream [s]
  };
  // Called on the stream connection's thread with the 0-based index of the stream connection and
  // the 0-based step within it; may sleep to pace the stream.
  using Generator = std::function<EmulatorAction(int connection, int step)>;

  explicit ReaderEmulator(Options options);
  ReaderEmulator() : ReaderEmulator(Options()) {}
  ~ReaderEmulator();

  // Binds and listens on 127.0.0.1; false with *error on failure.
  bool Start(std::string* error);
  void Stop();
  int port() const { return port_; }
  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_); }

  void SetGenerator(Generator generator);

  int puts() const { return puts_; }
  int starts() const { return starts_; }
  int stops() const { return stops_; }
  int stream_connections() const { return stream_connections_; }
  int unauthorized() const { return unauthorized_; }
  bool inventory_running() const { return running_; }
  std::string preset_body() const;  // the last preset PUT

 private:
  void AcceptLoop();
  void Serve(int fd);
  void ServeStream(int fd);

  Options options_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread accept_thread_;
  mutable std::mutex mutex_;
  std::vector<std::thread> workers_;
  std::vector<int> open_fds_;
  Generator generator_;
  std::string preset_body_;
  std::string preset_id_;
  std::atomic<int> puts_{0}, starts_{0}, stops_{0}, stream_connections_{0}, unauthorized_{0};
  std::atomic<bool> running_{false};
};

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_READER_EMULATOR_H_
