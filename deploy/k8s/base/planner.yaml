# The planner: one StatefulSet replica per group of robots, each with its own data-dir
# volume (a session lives on one replica and survives its restarts), reached by its
# stable name save-planner-K.save-planner.NAMESPACE.svc through the headless Service.
apiVersion: v1
kind: Service
metadata:
  name: save-planner
  labels:
    app.kubernetes.io/name: save-planner
spec:
  clusterIP: None
  # A replica's name resolves while it is not ready too (restoring its sessions, or its
  # call queue full): its robots must keep reaching it, and the probes still say how it is.
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: save-planner
  ports:
    - name: grpc
      port: 50051
      targetPort: 50051
      appProtocol: grpc
---
apiVersion: apps/v1
kind: StatefulSet
metadata:
  name: save-planner
  labels:
    app.kubernetes.io/name: save-planner
spec:
  serviceName: save-planner
  replicas: 2
  podManagementPolicy: Parallel
  selector:
    matchLabels:
      app.kubernetes.io/name: save-planner
  template:
    metadata:
      labels:
        app.kubernetes.io/name: save-planner
    spec:
      automountServiceAccountToken: false
      enableServiceLinks: false
      # shutdown_grace_s (5 s) for in-flight calls, then one second; the rest is margin.
      terminationGracePeriodSeconds: 15
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001             # the volume and the Secrets' files (mode 0440) belong to this group
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: planner
          image: save-planner
          args: ["--config=/etc/save/config/planner.yaml"]
          ports:
            - name: grpc
              containerPort: 50051
            - name: health
              containerPort: 50061
          # A restart restores every session from the data dir before it serves; the
          # startup probe waits for that (an apartment_4 session: 1.5 s).
          startupProbe:
            grpc:
              port: 50061
              service: save.v1.Planner
            periodSeconds: 2
            failureThreshold: 150
          readinessProbe:
            grpc:
              port: 50061
              service: save.v1.Planner
            periodSeconds: 5
            timeoutSeconds: 2
          livenessProbe:
            grpc:
              port: 50061
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          # Measured (docs/deploy.md): 16 sessions deciding back to back use both cores;
          # one session exploring apartment_4, the largest world, adds ~100 MiB, so 16
          # need ~1.6 GiB (max_memory_mib 1536 in the config). Requests equal limits:
          # planning time is what the robots wait for.
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: data
              mountPath: /var/lib/save
            - name: config
              mountPath: /etc/save/config
              readOnly: true
            - name: tls
              mountPath: /etc/save/tls
              readOnly: true
            - name: tokens
              mountPath: /etc/save/tokens
              readOnly: true
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: config
          configMap:
            name: save-config
        - name: tls
          secret:
            secretName: save-tls
            defaultMode: 0440
        - name: tokens
          secret:
            secretName: save-tokens
            defaultMode: 0440
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
  volumeClaimTemplates:
    - metadata:
        name: data
      spec:
        accessModes: ["ReadWriteOnce"]
        resources:
          requests:
            storage: 10Gi
