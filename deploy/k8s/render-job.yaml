# edgebench render as a Kubernetes Indexed Job: pod k renders part k of 16.
# kubectl apply -f deploy/k8s/render-job.yaml; when all pods succeeded, run
#   edgebench render --merge /data/views/part-0 ... /data/views/part-15 --out /data/views/all
# Retried pods resume their part (--resume keeps finished objects); the merge equals one run
# byte for byte. The part count is given explicitly.
apiVersion: batch/v1
kind: Job
metadata:
  name: edgebench-render
spec:
  completionMode: Indexed
  completions: 16          # = --num-shards below
  parallelism: 16
  backoffLimit: 32
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: render
          image: registry.example.com/edgebench:latest   # an image with edgebench installed
          command: ["/bin/sh", "-c"]
          args:
            - exec edgebench render --input /data/objaverse.txt
                --out /data/views/part-$(JOB_COMPLETION_INDEX)
                --shard-index $(JOB_COMPLETION_INDEX) --num-shards 16
                --layout gobjaverse --tar --threads 8 --resume --quiet
          resources:
            requests: {cpu: "8", memory: 8Gi}
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: edgebench-data}
