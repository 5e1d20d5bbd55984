# edgebench prep as a Kubernetes Indexed Job: pod k prepares part k of EDGEBENCH_NUM_PARTS.
# kubectl apply -f deploy/k8s/prep-job.yaml; when all pods succeeded, run
#   edgebench merge /data/shards/part-0 ... /data/shards/part-15 --out /data/shards/all
# Pods that are retried resume their part (--resume) with byte-identical results; the part
# count is given explicitly, and a pod that overlaps a live retry is refused by the lock.
apiVersion: batch/v1
kind: Job
metadata:
  name: edgebench-prep
spec:
  completionMode: Indexed
  completions: 16          # = --num-shards below
  parallelism: 16
  backoffLimit: 32
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: prep
          image: registry.example.com/edgebench:latest   # an image with edgebench installed
          command: ["/bin/sh", "-c"]
          args:
            - exec edgebench prep --input /data/objaverse.jsonl
                --out /data/shards/part-$(JOB_COMPLETION_INDEX)
                --shard-index $(JOB_COMPLETION_INDEX) --num-shards 16 --threads 8 --resume
          resources:
            requests: {cpu: "8", memory: 8Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: edgebench-data}
