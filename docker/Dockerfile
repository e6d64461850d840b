# syntax=docker/dockerfile:1
# UUV depth-control stack: every service of build/bin in one image (Debian 12, Fast DDS 2.9.1).
#
#   docker build -f docker/Dockerfile -t uuv-stack .        (context = the repository root)
#   docker compose -f docker/compose.yaml --profile sim up   (builds it too)
#
# The sources are built at /opt/uuv, the same path they have in the runtime image: the
# compiled-in defaults (UUV_DDS_PROFILES_FILE, UUV_DEFAULT_VEHICLE = /opt/uuv/configs/...,
# uuv_bag's UUV_IDL_DIR = /opt/uuv/idl) are valid at run time without options.

# ---- build stage ------------------------------------------------------------------------
FROM debian:bookworm AS build
ARG DEBIAN_FRONTEND=noninteractive
# The Makefile's APT_PACKAGES minus the test-only, benchmark and demo ones (libgtest-dev,
# libgmock-dev, libbenchmark-dev, python3, python3-matplotlib, fastdds-tools, iproute2, procps).
# fastdds-tools is only unpacked (apt-get download): the runtime needs its one C++ program,
# fast-discovery-server, not the Python `fastdds` wrapper that would pull python3 in.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      cmake g++ make pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev \
      libspdlog-dev libfmt-dev libzstd-dev libfastrtps-dev libfastcdr-dev fastddsgen nlohmann-json3-dev \
      libboost-dev \
 && cd /tmp && apt-get download fastdds-tools && dpkg-deb -x fastdds-tools_*.deb /opt/fastdds-tools \
 && rm -rf /var/lib/apt/lists/* /tmp/fastdds-tools_*.deb
WORKDIR /opt/uuv
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY idl/ idl/
COPY common/ common/
COPY services/ services/
COPY tools/ tools/
COPY configs/ configs/
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DUUV_BUILD_TESTS=OFF -DUUV_BUILD_BENCH=OFF \
 && cmake --build build -j"$(nproc)" \
 && strip --strip-unneeded $(find build/bin -type f -perm -u+x -exec sh -c 'head -c4 "$1" | grep -q ELF' _ {} \; -print) \
 && install -D -m 0755 "$(readlink -f /opt/fastdds-tools/usr/bin/fast-discovery-server)" /opt/uuv/build/bin/fast-discovery-server

# ---- runtime root file system -----------------------------------------------------------
FROM debian:bookworm-slim AS rootfs
ARG DEBIAN_FRONTEND=noninteractive
# Runtime libraries of build/bin (checked against `ldd` + `dpkg -S` by
# tests/deploy/check_deploy.py): libfastrtps2.9 pulls libfoonathan-memory0.7.2, libtinyxml2-9,
# libssl3, libsqlite3-0; libspdlog1.10 pulls libfmt9. Then everything no service reads goes:
# apt's package lists and caches, documentation, man pages, locales (the services log in
# English, C locale), debconf's and dpkg's logs and the apt/dpkg tools' own caches. dpkg's
# database stays (the image can still be inspected with dpkg -l / dpkg -S).
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libfastrtps2.9 libfastcdr1 libyaml-cpp0.7 libspdlog1.10 libfmt9 libzstd1 \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/* /var/log/* /usr/share/doc/* /usr/share/man/* \
      /usr/share/info/* /usr/share/locale/* /usr/share/lintian /usr/share/common-licenses \
      /var/cache/debconf/*-old /var/lib/dpkg/*-old
# Non-root user; dialout (gid 20) for the serial backends (thruster ESC bridge, depth sensor).
RUN groupadd --system --gid 10001 uuv \
 && useradd --system --uid 10001 --gid uuv --groups dialout --home-dir /opt/uuv --shell /usr/sbin/nologin uuv \
 && mkdir -p /recordings /data /hil \
 && chown uuv:uuv /recordings /data /hil
COPY docker/healthcheck.sh /usr/local/bin/uuv-healthcheck
RUN chmod 0755 /usr/local/bin/uuv-healthcheck

# ---- runtime stage: the root file system above as ONE layer -----------------------------
# (files deleted in a later layer of a FROM debian image would still be in its base layer)
FROM scratch AS runtime
COPY --from=rootfs / /
COPY --from=build /opt/uuv/build/bin/ /opt/uuv/bin/
# The programs' default data files (<exe_dir>/../share/uuv: --vehicle, --profiles defaults).
COPY --from=build /opt/uuv/build/share/ /opt/uuv/share/
COPY --from=build /opt/uuv/idl/ /opt/uuv/idl/
COPY configs/ /opt/uuv/configs/
ENV PATH=/opt/uuv/bin:/usr/local/bin:/usr/local/sbin:/usr/sbin:/usr/bin:/sbin:/bin \
    FASTRTPS_DEFAULT_PROFILES_FILE=/opt/uuv/configs/dds/profiles.xml
USER uuv
WORKDIR /data
# A compose service replaces the command; alone, the image runs the whole simulated stack.
CMD ["uuv_launch", "/opt/uuv/configs/launch/sim.yaml"]
