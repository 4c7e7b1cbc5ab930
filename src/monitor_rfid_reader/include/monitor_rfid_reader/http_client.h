// Minimal HTTP(S) client of the reader's REST interface, on libcurl: basic authentication,
// timeouts, and a streaming GET whose body is handed over chunk by chunk. One instance per
// thread (a curl easy handle is not thread-safe); distinct instances may run concurrently.
#ifndef MONITOR_RFID_READER_HTTP_CLIENT_H_
#define MONITOR_RFID_READER_HTTP_CLIENT_H_

#include <functional>
#include <string>
#include <string_view>

namespace monitor_rfid_reader {

struct HttpResult {
  bool transport_ok = false;  // a response was received (any status)
  long status = 0;            // HTTP status code (0 when !transport_ok)
  std::string body;
  std::string error;  // one line: what failed (transport error or status + body excerpt)
  bool ok() const { return transport_ok && status >= 200 && status < 300; }
};

struct HttpClientOptions {
  std::string base_url;  // "https://host[:port]"; paths are appended
  std::string username;
  std::string password;
  bool verify_tls = false;
  double connect_timeout_s = 3.0;
};

class HttpClient {
 public:
  explicit HttpClient(HttpClientOptions options);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  // method: "GET", "PUT", "POST"; body sent as application/json when not empty.
  HttpResult Request(const std::string& method, const std::string& path, const std::string& body,
                     double timeout_s);

  // GET path, calling on_data(bytes) for each piece of the body as it arrives, until the server
  // ends the response, no byte arrives for idle_timeout_s, or should_stop() returns true (polled
  // at least every 100 ms). on_status is called once with the status before any data; a non-2xx
  // status ends the stream with its body in the result.
  HttpResult Stream(const std::string& path, double idle_timeout_s,
                    const std::function<void(std::string_view)>& on_data,
                    const std::function<bool()>& should_stop,
                    const std::function<void()>& on_poll = nullptr);

  const std::string& base_url() const { return options_.base_url; }

 private:
  void Prepare(const std::string& path);
  HttpClientOptions options_;
  void* curl_ = nullptr;  // CURL*
};

// One-line description of a failed result, for logs: "<url>: <what>".
std::string DescribeFailure(const std::string& url, const HttpResult& result);

}  // namespace monitor_rfid_reader

#endif  // MONITOR_RFID_READER_HTTP_CLIENT_H_
