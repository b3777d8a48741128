# The showcase's 240-frame shot at 1280x720 as a Kubernetes Indexed Job: 8 pods, each given its
# index in JOB_COMPLETION_INDEX, render 30 frames each (`--shard auto/8`) into one shared
# volume, with a manifest per shard. A failed pod is retried with the same index and writes the
# same bytes. When the Job completes, check the whole with
#   kubectl run ... glint-merge /frames/showcase   (see docs/many-machines.md)
# tests/it/examples/shards.rs parses this file and runs its command locally with the variable set.
apiVersion: batch/v1
kind: Job
metadata:
  name: glint-showcase-sequence
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  # Retry an index that fails, up to twice, without failing the other indices.
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: render
          image: glint-sequence:latest
          command:
            - showcase
            - --headless
            - --frames
            - "240"
            - --size
            - 1280x720
            - --sequence
            - /frames/showcase
            - --shard
            - auto/8
            - --out
            - /tmp/last.png
          resources:
            requests:
              cpu: "4"
              memory: 2Gi
          volumeMounts:
            - name: frames
              mountPath: /frames
      volumes:
        - name: frames
          persistentVolumeClaim:
            claimName: glint-frames
