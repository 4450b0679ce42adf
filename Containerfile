# corral for Kubernetes (README, "Beyond one machine"): build with cargo,
# run on slim Debian. Untested here: its base images come from a container
# registry these machines cannot reach.
FROM docker.io/library/rust:1-bookworm AS build
WORKDIR /src
COPY Cargo.toml Cargo.lock ./
COPY src src
COPY benches benches
COPY examples examples
COPY tests tests
COPY worlds worlds
RUN cargo build --release --locked --bin corral

FROM docker.io/library/debian:bookworm-slim
COPY --from=build /src/target/release/corral /usr/local/bin/corral
COPY worlds /work/worlds
WORKDIR /work
ENTRYPOINT ["corral"]
