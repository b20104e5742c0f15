# Multi-stage build on Debian 12 packages only. The build stage installs exactly the package
# set of tools/packages.txt (CI checks this), and Debian's Node.js and npm, which bundle the
# playground page (npm ci of web/package-lock.json) into the binary; the runtime stage has no
# compiler and no Node.js.
FROM debian:12 AS build
COPY tools/packages.txt /tmp/packages.txt
RUN apt-get update \
 && apt-get install -y --no-install-recommends $(grep -v '^#' /tmp/packages.txt) \
 && apt-get install -y --no-install-recommends nodejs npm \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . .
# npm ci (inside the CMake build) trusts the CA certificates of docker/certs/ as well (README there).
RUN cat docker/certs/*.crt > /tmp/extra-ca.pem 2>/dev/null || true; \
    export NODE_EXTRA_CA_CERTS=/tmp/extra-ca.pem \
 && cmake -S . -B /build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCBTREQ_WERROR=ON -DCBTREQ_BENCH=OFF -DCBTREQ_TESTS=OFF -DCBTREQ_WEB=ON \
 && cmake --build /build -j"$(nproc)" --target cbtreq \
 && cmake --install /build --prefix /opt/cbtreq

FROM debian:12-slim
RUN apt-get update \
 && apt-get install -y --no-install-recommends libz3-4 libcpp-httplib0.11 libspdlog1.10 libfmt9 libpugixml1v5 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --no-create-home cbtreq
COPY --from=build /opt/cbtreq /usr/local
USER 10001
ENV CBTREQ_HOST=0.0.0.0 CBTREQ_PORT=8080 CBTREQ_LOG_FORMAT=json
EXPOSE 8080
# `cbtreq probe` without a URL asks 127.0.0.1 at the port CBTREQ_PORT_FILE holds (the compose file
# sets it), else at CBTREQ_PORT, so the check follows the port.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 CMD ["cbtreq", "probe"]
ENTRYPOINT ["cbtreq"]
CMD ["serve"]
