# Robot image: the composed PERAL process. Built from the same package list as ./dev and CI.
FROM debian:12 AS build
COPY docker/packages.txt /tmp/packages.txt
RUN apt-get update && \
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(grep -v '^\s*#' /tmp/packages.txt) && \
    rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /src/build -G Ninja -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DPERAL_BENCHMARKS=OFF && \
    cmake --build /src/build

FROM build AS robot
WORKDIR /src
# Containers often lack a shared /dev/shm: the robot config keeps DDS on UDP (shared_memory: false).
ENTRYPOINT ["/src/build/bin/peral", "run", "config/robot.yaml"]

FROM build AS station
WORKDIR /src
ENTRYPOINT ["/src/build/bin/peral", "topics"]
