# Envoy v3 in front of asbuiltd, for deployments that want one (a shared
# edge proxy, certificates managed there). Not needed otherwise: asbuiltd's
# own HTTP gateway already serves REST/JSON and gRPC-web with CORS.
#
#   gRPC and gRPC-web  (/asbuilt.v1.<Service>/<Method>) -> asbuiltd gRPC port 50051 (HTTP/2)
#   everything else    (REST /v1/..., /healthz, /metrics, dashboard) -> asbuiltd HTTP gateway 8081
#
# UNTESTED: Envoy is not installed on the machine this was written on; it
# follows the v3 API of Envoy 1.27+ (CORS as typed_per_filter_config). See
# docs/gateway.md ("Envoy") for the ports to change and what to check.
static_resources:
  listeners:
    - name: asbuilt_edge
      address:
        socket_address: { address: 0.0.0.0, port_value: 8080 }
      filter_chains:
        - filters:
            - name: envoy.filters.network.http_connection_manager
              typed_config:
                "@type": type.googleapis.com/envoy.extensions.filters.network.http_connection_manager.v3.HttpConnectionManager
                stat_prefix: asbuilt_edge
                codec_type: AUTO  # HTTP/1.1 (browsers, curl) and HTTP/2 (native gRPC clients)
                # Bounds like asbuiltd's own gateway: 64 KiB of headers, idle streams closed.
                max_request_headers_kb: 64
                stream_idle_timeout: 300s
                request_timeout: 0s  # WatchJob and downloads last as long as the job or file
                route_config:
                  name: asbuilt_routes
                  virtual_hosts:
                    - name: asbuilt
                      domains: ["*"]
                      typed_per_filter_config:
                        envoy.filters.http.cors:
                          "@type": type.googleapis.com/envoy.extensions.filters.http.cors.v3.CorsPolicy
                          allow_origin_string_match:
                            - exact: "https://dashboard.example.com"  # your dashboard's origin
                          allow_methods: "GET, HEAD, POST, PUT, DELETE, OPTIONS"
                          allow_headers: "authorization, content-type, x-grpc-web, x-user-agent, grpc-timeout, accept"
                          expose_headers: "grpc-status, grpc-message, content-length, content-disposition, asbuilt-upload-id"
                          max_age: "600"
                      routes:
                        - match: { prefix: "/asbuilt.v1." }
                          route:
                            cluster: asbuiltd_grpc
                            timeout: 0s  # no overall limit: server-streaming calls
                            max_stream_duration:
                              grpc_timeout_header_max: 0s  # honour the client's grpc-timeout
                        - match: { prefix: "/" }
                          route:
                            cluster: asbuiltd_http
                            timeout: 0s
                http_filters:
                  # Order matters: grpc_web turns gRPC-web into gRPC before the
                  # router; cors answers preflights itself.
                  - name: envoy.filters.http.grpc_web
                    typed_config:
                      "@type": type.googleapis.com/envoy.extensions.filters.http.grpc_web.v3.GrpcWeb
                  - name: envoy.filters.http.cors
                    typed_config:
                      "@type": type.googleapis.com/envoy.extensions.filters.http.cors.v3.Cors
                  - name: envoy.filters.http.router
                    typed_config:
                      "@type": type.googleapis.com/envoy.extensions.filters.http.router.v3.Router

  clusters:
    # asbuiltd --listen 127.0.0.1:50051: gRPC needs HTTP/2 upstream.
    - name: asbuiltd_grpc
      type: STATIC
      connect_timeout: 1s
      lb_policy: ROUND_ROBIN
      typed_extension_protocol_options:
        envoy.extensions.upstreams.http.v3.HttpProtocolOptions:
          "@type": type.googleapis.com/envoy.extensions.upstreams.http.v3.HttpProtocolOptions
          explicit_http_config:
            http2_protocol_options:
              max_concurrent_streams: 256  # asbuiltd serves at most 256 calls at once
      load_assignment:
        cluster_name: asbuiltd_grpc
        endpoints:
          - lb_endpoints:
              - endpoint:
                  address:
                    socket_address: { address: 127.0.0.1, port_value: 50051 }

    # asbuiltd's HTTP gateway (--http-listen 127.0.0.1:8081): HTTP/1.1.
    - name: asbuiltd_http
      type: STATIC
      connect_timeout: 1s
      lb_policy: ROUND_ROBIN
      load_assignment:
        cluster_name: asbuiltd_http
        endpoints:
          - lb_endpoints:
              - endpoint:
                  address:
                    socket_address: { address: 127.0.0.1, port_value: 8081 }
