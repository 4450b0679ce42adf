# corral's container image: the binary and worlds/ on Debian bookworm-slim.
#
# With a container registry, from source (the default target, `runtime`):
#   podman build -t corral -f Containerfile .
# Without one (what CI does): make the base from Debian's packages, build
# corral on the host, and build the `prebuilt` target from a context that
# holds this file, worlds/ and target/release/corral:
#   mmdebstrap --variant=minbase bookworm base.tar
#   podman import base.tar localhost/debian:bookworm-slim
#   podman build --target prebuilt --build-arg RUNTIME_IMAGE=localhost/debian:bookworm-slim \
#     -t corral -f Containerfile CONTEXT
# `.ci/container_check` does the second and checks that shards run in
# containers merge to what one run on the host writes, byte for byte.
ARG BUILD_IMAGE=docker.io/library/rust:1-bookworm
ARG RUNTIME_IMAGE=docker.io/library/debian:bookworm-slim

FROM ${BUILD_IMAGE} AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock build.rs ./
COPY src src
COPY benches benches
COPY examples examples
COPY tests tests
COPY worlds worlds
RUN cargo build --release --locked --bin corral

# What both targets share: the worlds, the working directory, the entry point.
FROM ${RUNTIME_IMAGE} AS base
COPY worlds /work/worlds
WORKDIR /work
ENTRYPOINT ["corral"]

# The binary built outside the image (by CI, or by you with cargo).
FROM base AS prebuilt
COPY target/release/corral /usr/local/bin/corral

# The binary built in the image's build stage (the default target).
FROM base AS runtime
COPY --from=build /src/target/release/corral /usr/local/bin/corral
