# corral compare as a Kubernetes Indexed Job: pod k runs shard k of SHARDS
# (JOB_COMPLETION_INDEX is k) into /results/k, and `corral merge
# /results/[0-9]* --out /results/merged` then writes what one unsharded run
# writes, byte for byte. completions must equal SHARDS (a test checks it).
#
# The results volume is one claim that every pod mounts at once, so it must
# be ReadWriteMany (NFS, CephFS, a cloud file store): pods of one Job land
# on different nodes, and the merge needs every shard's directory in one
# place. With only ReadWriteOnce storage, give each pod its own volume
# instead and copy the shard directories together before merging.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: corral-results
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 5Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: corral-compare
spec:
  completions: 100
  parallelism: 20
  completionMode: Indexed
  backoffLimit: 10
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: corral
          image: your-registry/corral:latest
          command: ["sh", "-c"]
          args:
            - corral compare "$WORLD" --trials "$TRIALS" --jobs "$JOBS"
              --shard "${JOB_COMPLETION_INDEX}/${SHARDS}" --out "/results/${JOB_COMPLETION_INDEX}"
          env:
            - { name: WORLD, value: worlds/paper.toml }
            - { name: TRIALS, value: "10000" }
            - { name: SHARDS, value: "100" }
            - { name: JOBS, value: "4" }
          resources:
            requests: { cpu: "4" }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: corral-results }
