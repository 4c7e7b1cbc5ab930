#include "monitor_rfid_reader/reader_emulator.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "monitor_rfid_reader/event_parser.h"

namespace monitor_rfid_reader {
namespace {

std::string Base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) |
                       (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v =
        (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

bool SendAll(int fd, const std::string& data) {
  size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::send(fd, data.data() + off, data.size() - off, MSG_NOSIGNAL);
    if (n <= 0) return false;
    off += static_cast<size_t>(n);
  }
  return true;
}

// Waits up to timeout_ms for readability; returns false when the peer closed or on error.
bool PeerAlive(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return r == 0;
  char buf[256];
  const ssize_t n = ::recv(fd, buf, sizeof(buf), MSG_DONTWAIT);
  return n > 0;
}

std::string Response(int status, const std::string& reason, const std::string& body,
                     const std::string& extra_headers = "") {
  return "HTTP/1.1 " + std::to_string(status) + " " + reason +
         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n" + extra_headers + "\r\n" + body;
}

}  // namespace

std::string MakeTagEventLine(const std::string& epc_hex, int antenna_port, int peak_rssi_cdbm,
                             int frequency_khz, double phase_deg, std::int64_t last_seen_us,
                             std::int64_t sent_us) {
  char phase[32];
  std::snprintf(phase, sizeof(phase), "%.2f", phase_deg);
  return "{\"timestamp\":\"" + FormatIso8601Us(sent_us) +
         "\",\"eventType\":\"tagInventory\",\"tagInventoryEvent\":{\"epcHex\":\"" + epc_hex +
         "\",\"antennaPort\":" + std::to_string(antenna_port) +
         ",\"peakRssiCdbm\":" + std::to_string(peak_rssi_cdbm) +
         ",\"frequency\":" + std::to_string(frequency_khz) + ",\"phaseAngle\":" + phase +
         ",\"lastSeenTime\":\"" + FormatIso8601Us(last_seen_us) + "\"}}\n";
}

ReaderEmulator::ReaderEmulator(Options options) : options_(std::move(options)) {}

ReaderEmulator::~ReaderEmulator() { Stop(); }

void ReaderEmulator::SetGenerator(Generator generator) {
  std::lock_guard<std::mutex> lock(mutex_);
  generator_ = std::move(generator);
}

std::string ReaderEmulator::preset_body() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return preset_body_;
}

bool ReaderEmulator::Start(std::string* error) {
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(options_.port));
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      ::listen(listen_fd_, 16) != 0) {
    *error = "bind 127.0.0.1:" + std::to_string(options_.port) + ": " + std::strerror(errno);
    ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  }
  socklen_t len = sizeof(addr);
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  stop_ = false;
  accept_thread_ = std::thread([this] { AcceptLoop(); });
  return true;
}

void ReaderEmulator::Stop() {
  stop_ = true;
  if (accept_thread_.joinable()) accept_thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  listen_fd_ = -1;
  std::vector<std::thread> workers;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (int fd : open_fds_) ::shutdown(fd, SHUT_RDWR);
    workers.swap(workers_);
  }
  for (auto& w : workers) w.join();
}

void ReaderEmulator::AcceptLoop() {
  while (!stop_) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const int fd = ::accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) continue;
    // Small chunks must leave at once (no Nagle delay against the client's delayed ACKs).
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    std::lock_guard<std::mutex> lock(mutex_);
    open_fds_.push_back(fd);
    workers_.emplace_back([this, fd] {
      Serve(fd);
      {
        std::lock_guard<std::mutex> l(mutex_);
        open_fds_.erase(std::remove(open_fds_.begin(), open_fds_.end(), fd), open_fds_.end());
      }
      ::close(fd);
    });
  }
}

void ReaderEmulator::Serve(int fd) {
  std::string in;
  char buf[4096];
  size_t header_end = std::string::npos;
  while (!stop_ && (header_end = in.find("\r\n\r\n")) == std::string::npos) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) return;
    in.append(buf, static_cast<size_t>(n));
    if (in.size() > 1 << 20) return;
  }
  if (header_end == std::string::npos) return;
  const std::string head = in.substr(0, header_end);
  std::string method, path;
  {
    const size_t sp1 = head.find(' '), sp2 = head.find(' ', sp1 + 1);
    if (sp1 == std::string::npos || sp2 == std::string::npos) return;
    method = head.substr(0, sp1);
    path = head.substr(sp1 + 1, sp2 - sp1 - 1);
  }
  std::string auth;
  size_t content_length = 0;
  size_t pos = head.find("\r\n");
  while (pos != std::string::npos && pos < head.size()) {
    const size_t next = head.find("\r\n", pos + 2);
    std::string line =
        head.substr(pos + 2, next == std::string::npos ? std::string::npos : next - pos - 2);
    const size_t colon = line.find(':');
    if (colon != std::string::npos) {
      std::string name = line.substr(0, colon);
      std::transform(name.begin(), name.end(), name.begin(), ::tolower);
      std::string value = line.substr(colon + 1);
      value.erase(0, value.find_first_not_of(' '));
      if (name == "authorization") auth = value;
      if (name == "content-length") {
        try {
          content_length = std::stoul(value);
        } catch (const std::exception&) {
          SendAll(fd, Response(400, "Bad Request", ""));
          return;
        }
      }
    }
    pos = next;
  }
  std::string body = in.substr(header_end + 4);
  while (!stop_ && body.size() < content_length) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) return;
    body.append(buf, static_cast<size_t>(n));
  }
  if (auth != "Basic " + Base64(options_.username + ":" + options_.password)) {
    ++unauthorized_;
    SendAll(fd, Response(401, "Unauthorized", "{\"message\":\"Unauthorized\"}",
                         "WWW-Authenticate: Basic realm=\"reader\"\r\n"));
    return;
  }
  const std::string presets = "/api/v1/profiles/inventory/presets/";
  if (method == "GET" && path == "/api/v1/data/stream") {
    ServeStream(fd);
  } else if (method == "POST" && path == "/api/v1/profiles/stop") {
    ++stops_;
    running_ = false;
    SendAll(fd, Response(204, "No Content", ""));
  } else if (method == "GET" && path == "/api/v1/status") {
    SendAll(fd, Response(200, "OK",
                         std::string("{\"status\":\"") + (running_ ? "running" : "idle") + "\"}"));
  } else if (path.rfind(presets, 0) == 0) {
    std::string id = path.substr(presets.size());
    const bool start = id.size() > 6 && id.compare(id.size() - 6, 6, "/start") == 0;
    if (start) id.resize(id.size() - 6);
    if (method == "PUT" && !start) {
      if (nlohmann::json::parse(body, nullptr, false).is_discarded()) {
        SendAll(fd, Response(400, "Bad Request", "{\"message\":\"invalid JSON\"}"));
        return;
      }
      ++puts_;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        preset_body_ = body;
        preset_id_ = id;
      }
      SendAll(fd, Response(204, "No Content", ""));
    } else if (method == "POST" && start) {
      bool known;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        known = id == preset_id_;
      }
      if (!known) {
        SendAll(fd, Response(404, "Not Found", "{\"message\":\"preset not found\"}"));
        return;
      }
      ++starts_;
      running_ = true;
      SendAll(fd, Response(204, "No Content", ""));
    } else {
      SendAll(fd, Response(405, "Method Not Allowed", ""));
    }
  } else {
    SendAll(fd, Response(404, "Not Found", "{\"message\":\"no such endpoint\"}"));
  }
}

void ReaderEmulator::ServeStream(int fd) {
  const int connection = stream_connections_++;
  if (!SendAll(fd,
               "HTTP/1.1 200 OK\r\nContent-Type: application/x-ndjson\r\n"
               "Transfer-Encoding: chunked\r\n\r\n")) {
    return;
  }
  Generator generator;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    generator = generator_;
  }
  const auto chunk = [](const std::string& data) {
    char size[32];
    std::snprintf(size, sizeof(size), "%zx\r\n", data.size());
    return size + data + "\r\n";
  };
  for (int step = 0; !stop_; ++step) {
    EmulatorAction a = generator ? generator(connection, step) : EmulatorAction();
    switch (a.kind) {
      case EmulatorAction::Kind::kSend:
        if (!a.data.empty() && !SendAll(fd, chunk(a.data))) return;
        break;
      case EmulatorAction::Kind::kDrop:
        ::shutdown(fd, SHUT_RDWR);
        return;
      case EmulatorAction::Kind::kEnd:
        SendAll(fd, "0\r\n\r\n");
        return;
      case EmulatorAction::Kind::kHold: {
        auto last = std::chrono::steady_clock::now();
        while (!stop_ && PeerAlive(fd, 50)) {
          const auto now = std::chrono::steady_clock::now();
          if (std::chrono::duration<double>(now - last).count() >= options_.keep_alive_s) {
            if (!SendAll(fd, chunk("\r\n"))) return;
            last = now;
          }
        }
        return;
      }
    }
  }
}

}  // namespace monitor_rfid_reader
