# AsBuilt on Debian 12: the same package list as scripts/setup and CI.
#   docker build -f deploy/Dockerfile -t asbuilt .
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive
COPY deploy/debian-packages.txt /tmp/debian-packages.txt
RUN apt-get update -qq \
 && sed -e 's/#.*//' -e 's/[[:space:]]//g' /tmp/debian-packages.txt | grep -v '^$' \
    | xargs apt-get install -y -qq --no-install-recommends nodejs npm \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY . /src
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DASBUILT_BUILD_BENCH=OFF \
 && ninja -C build \
 && ctest --test-dir build --output-on-failure
ENV PATH="/src/build/bin:${PATH}"
