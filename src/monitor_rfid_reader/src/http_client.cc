#include "monitor_rfid_reader/http_client.h"

#include <mutex>

#include <curl/curl.h>

namespace monitor_rfid_reader {
namespace {

std::once_flag g_curl_init;

struct StreamState {
  const std::function<void(std::string_view)>* on_data = nullptr;
  long status = 0;
  std::string error_body;
  bool stopped = false;
};

size_t AppendBody(char* data, size_t size, size_t n, void* user) {
  static_cast<std::string*>(user)->append(data, size * n);
  return size * n;
}

size_t StreamBody(char* data, size_t size, size_t n, void* user) {
  auto* st = static_cast<StreamState*>(user);
  if (st->error_body.size() < 4096 && st->status >= 300) {
    st->error_body.append(data, size * n);
  } else if (st->status < 300) {
    (*st->on_data)(std::string_view(data, size * n));
  }
  return size * n;
}

// The status line has been parsed when the first body byte arrives.
size_t StreamWrite(char* data, size_t size, size_t n, void* user) {
  auto* pair = static_cast<std::pair<CURL*, StreamState*>*>(user);
  if (pair->second->status <= 1) {
    long s = 0;
    curl_easy_getinfo(pair->first, CURLINFO_RESPONSE_CODE, &s);
    pair->second->status = s;
  }
  return StreamBody(data, size, n, pair->second);
}

std::string Excerpt(const std::string& body) {
  std::string e = body.substr(0, 200);
  for (char& c : e) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return e;
}

}  // namespace

std::string DescribeFailure(const std::string& url, const HttpResult& result) {
  return url + ": " + result.error;
}

HttpClient::HttpClient(HttpClientOptions options) : options_(std::move(options)) {
  std::call_once(g_curl_init, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
  curl_ = curl_easy_init();
}

HttpClient::~HttpClient() { curl_easy_cleanup(static_cast<CURL*>(curl_)); }

void HttpClient::Prepare(const std::string& path) {
  CURL* c = static_cast<CURL*>(curl_);
  curl_easy_reset(c);
  const std::string url = options_.base_url + path;
  curl_easy_setopt(c, CURLOPT_URL, url.c_str());
  curl_easy_setopt(c, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(c, CURLOPT_CONNECTTIMEOUT_MS,
                   static_cast<long>(options_.connect_timeout_s * 1000.0));
  if (!options_.username.empty() || !options_.password.empty()) {
    curl_easy_setopt(c, CURLOPT_HTTPAUTH, CURLAUTH_BASIC);
    curl_easy_setopt(c, CURLOPT_USERNAME, options_.username.c_str());
    curl_easy_setopt(c, CURLOPT_PASSWORD, options_.password.c_str());
  }
  curl_easy_setopt(c, CURLOPT_SSL_VERIFYPEER, options_.verify_tls ? 1L : 0L);
  curl_easy_setopt(c, CURLOPT_SSL_VERIFYHOST, options_.verify_tls ? 2L : 0L);
  curl_easy_setopt(c, CURLOPT_TCP_KEEPALIVE, 1L);
}

HttpResult HttpClient::Request(const std::string& method, const std::string& path,
                               const std::string& body, double timeout_s) {
  HttpResult result;
  CURL* c = static_cast<CURL*>(curl_);
  if (!c) {
    result.error = "curl_easy_init failed";
    return result;
  }
  Prepare(path);
  curl_slist* headers = nullptr;
  headers = curl_slist_append(headers, "Content-Type: application/json");
  headers = curl_slist_append(headers, "Accept: application/json");
  // No "Expect: 100-continue" round trip for bodies over 1 KiB (a preset with many antennas).
  headers = curl_slist_append(headers, "Expect:");
  curl_easy_setopt(c, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(c, CURLOPT_CUSTOMREQUEST, method.c_str());
  if (method != "GET") {
    curl_easy_setopt(c, CURLOPT_POSTFIELDS, body.c_str());
    curl_easy_setopt(c, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
  }
  curl_easy_setopt(c, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout_s * 1000.0));
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, AppendBody);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &result.body);
  const CURLcode code = curl_easy_perform(c);
  curl_slist_free_all(headers);
  if (code != CURLE_OK) {
    result.error = method + " " + path + ": " + curl_easy_strerror(code);
    return result;
  }
  result.transport_ok = true;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &result.status);
  if (!result.ok()) {
    result.error = method + " " + path + ": HTTP " + std::to_string(result.status) +
                   (result.status == 401 ? " Unauthorized (check username and password)" : "") +
                   (result.body.empty() ? "" : ": " + Excerpt(result.body));
  }
  return result;
}

HttpResult HttpClient::Stream(const std::string& path, double idle_timeout_s,
                              const std::function<void(std::string_view)>& on_data,
                              const std::function<bool()>& should_stop,
                              const std::function<void()>& on_poll) {
  HttpResult result;
  CURL* c = static_cast<CURL*>(curl_);
  if (!c) {
    result.error = "curl_easy_init failed";
    return result;
  }
  Prepare(path);
  StreamState st;
  st.on_data = &on_data;
  curl_easy_setopt(c, CURLOPT_HTTPGET, 1L);
  curl_easy_setopt(c, CURLOPT_WRITEFUNCTION, StreamWrite);
  std::pair<CURL*, StreamState*> pair(c, &st);
  curl_easy_setopt(c, CURLOPT_WRITEDATA, &pair);
  curl_easy_setopt(c, CURLOPT_LOW_SPEED_LIMIT, 1L);
  curl_easy_setopt(c, CURLOPT_LOW_SPEED_TIME, static_cast<long>(idle_timeout_s + 0.999));
  // The multi interface lets the loop poll should_stop() every 100 ms, whatever the traffic.
  CURLM* multi = curl_multi_init();
  curl_multi_add_handle(multi, c);
  CURLcode code = CURLE_OK;
  int running = 1;
  while (running) {
    if (curl_multi_perform(multi, &running) != CURLM_OK) {
      code = CURLE_RECV_ERROR;
      break;
    }
    if (on_poll) on_poll();
    if (should_stop()) {
      st.stopped = true;
      break;
    }
    if (running) curl_multi_poll(multi, nullptr, 0, 100, nullptr);
  }
  int queued = 0;
  while (CURLMsg* msg = curl_multi_info_read(multi, &queued)) {
    if (msg->msg == CURLMSG_DONE) code = msg->data.result;
  }
  curl_multi_remove_handle(multi, c);
  curl_multi_cleanup(multi);
  long status = 0;
  curl_easy_getinfo(c, CURLINFO_RESPONSE_CODE, &status);
  result.status = status;
  result.transport_ok = status != 0;
  if (st.stopped) {
    result.error = "stopped";
    return result;
  }
  if (status != 0 && (status < 200 || status >= 300)) {
    result.body = st.error_body;
    result.error = "GET " + path + ": HTTP " + std::to_string(status) +
                   (status == 401 ? " Unauthorized (check username and password)" : "") +
                   (st.error_body.empty() ? "" : ": " + Excerpt(st.error_body));
    return result;
  }
  if (code == CURLE_OPERATION_TIMEDOUT) {
    result.error = "GET " + path + ": no data for " + std::to_string(idle_timeout_s) + " s";
  } else if (code != CURLE_OK) {
    result.error = "GET " + path + ": " + curl_easy_strerror(code);
  } else {
    result.error = "GET " + path + ": the reader ended the stream";
  }
  return result;
}

}  // namespace monitor_rfid_reader
