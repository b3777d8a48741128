# The image deploy/kubernetes/sequence-job.yaml runs: the showcase and glint-merge, with Mesa's
# lavapipe for machines without a GPU (a GPU node's driver is found the same way, by Vulkan).
#   docker build -f deploy/Dockerfile --build-arg GLINT_REVISION=$(git rev-parse HEAD) -t glint-sequence .
FROM rust:1.88-bookworm AS build
ARG GLINT_REVISION=unknown
ENV GLINT_REVISION=${GLINT_REVISION}
WORKDIR /src
COPY . .
RUN cargo build --release --locked --example showcase --bin glint-merge

FROM debian:bookworm-slim
RUN apt-get update && apt-get install -y --no-install-recommends mesa-vulkan-drivers \
    && rm -rf /var/lib/apt/lists/*
COPY --from=build /src/target/release/examples/showcase /usr/local/bin/showcase
COPY --from=build /src/target/release/glint-merge /usr/local/bin/glint-merge
