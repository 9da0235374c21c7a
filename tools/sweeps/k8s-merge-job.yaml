# The merge after tools/sweeps/k8s-indexed-job.yaml has completed: writes /results/merged.
apiVersion: batch/v1
kind: Job
metadata:
  name: biped-sweep-merge
spec:
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: biped:latest
          workingDir: /biped
          command: ["tools/sweeps/merge.sh"]
          env:
            - name: OUT
              value: /results
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: biped-sweep }
