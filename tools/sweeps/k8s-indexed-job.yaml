# Kubernetes Indexed Job: four shards (JOB_COMPLETION_INDEX 0..3), then a merge Job.
#   kubectl apply -f tools/sweeps/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/biped-sweep --timeout=2h
#   kubectl apply -f tools/sweeps/k8s-merge-job.yaml
# The image holds the repository at /biped with target/release/xtask built (any image with
# the Rust toolchain: `cargo build --release -p xtask`); the volume `biped-sweep` (a
# ReadWriteMany claim) is shared by the shards and the merge. A pod that is evicted is
# retried (backoffLimitPerIndex: Kubernetes ≥ 1.29; delete that line on older clusters) and
# resumes its shard.
apiVersion: batch/v1
kind: Job
metadata:
  name: biped-sweep
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 3
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: biped:latest
          workingDir: /biped
          command: ["sh", "-c", "exec tools/sweeps/shard.sh \"$JOB_COMPLETION_INDEX\" 4"]
          env:
            - name: OUT
              value: /results
            - name: RAYON_NUM_THREADS
              value: "2"
          resources:
            requests: { cpu: "2", memory: 1Gi }
            limits: { memory: 2Gi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: biped-sweep }
