#include "server/gateway/gateway_context.h"

#include <algorithm>
#include <cctype>

#include "server/api/status_mapping.h"
#include "server/gateway/error_body.h"

namespace asbuilt::gateway {

HeaderList HeadersOf(const httplib::Request& request) {
  HeaderList headers;
  headers.reserve(request.headers.size());
  for (const auto& [key, value] : request.headers) headers.emplace_back(key, value);
  return headers;
}

void RespondError(httplib::Response& response, const grpc::Status& status) {
  response.status = api::HttpStatusFromGrpc(status.error_code());
  response.set_content(ErrorJson(status), "application/json");
}

void RespondError(httplib::Response& response, int http_status, const std::string& message) {
  response.status = http_status;
  response.set_content(ErrorJson(http_status, message), "application/json");
}

std::string MediaTypeOf(const httplib::Request& request) {
  std::string type = request.get_header_value("Content-Type");
  const size_t semicolon = type.find(';');
  if (semicolon != std::string::npos) type.resize(semicolon);
  while (!type.empty() && (type.back() == ' ' || type.back() == '\t')) type.pop_back();
  const size_t first = type.find_first_not_of(" \t");
  type = first == std::string::npos ? std::string() : type.substr(first);
  std::transform(type.begin(), type.end(), type.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return type;
}

}  // namespace asbuilt::gateway
