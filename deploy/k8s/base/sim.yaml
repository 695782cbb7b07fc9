# The simulator: stateless apart from the robot's episode in progress, so a Deployment
# behind an ordinary Service. One replica serves one episode at a time well; run one per
# concurrent episode (or the sweeps' Indexed Jobs, which bring their own).
apiVersion: v1
kind: Service
metadata:
  name: save-sim
  labels:
    app.kubernetes.io/name: save-sim
spec:
  selector:
    app.kubernetes.io/name: save-sim
  ports:
    - name: grpc
      port: 50052
      targetPort: 50052
      appProtocol: grpc
---
apiVersion: apps/v1
kind: Deployment
metadata:
  name: save-sim
  labels:
    app.kubernetes.io/name: save-sim
spec:
  replicas: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: save-sim
  template:
    metadata:
      labels:
        app.kubernetes.io/name: save-sim
    spec:
      automountServiceAccountToken: false
      enableServiceLinks: false
      terminationGracePeriodSeconds: 15
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001             # the Secrets' files (mode 0440) belong to this group
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: sim
          image: save-sim
          args: ["--config=/etc/save/config/sim.yaml"]
          ports:
            - name: grpc
              containerPort: 50052
            - name: health
              containerPort: 50062
          startupProbe:
            grpc:
              port: 50062
              service: save.v1.Simulator
            periodSeconds: 2
            failureThreshold: 30
          readinessProbe:
            grpc:
              port: 50062
              service: save.v1.Simulator
            periodSeconds: 5
            timeoutSeconds: 2
          livenessProbe:
            grpc:
              port: 50062
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          # A capture renders on the call's compute threads (2); the simulator of an
          # apartment_4 episode peaked at 55 MiB.
          resources:
            requests:
              cpu: "2"
              memory: 512Mi
            limits:
              cpu: "2"
              memory: 512Mi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: config
              mountPath: /etc/save/config
              readOnly: true
            - name: tls
              mountPath: /etc/save/tls
              readOnly: true
            - name: tokens
              mountPath: /etc/save/tokens
              readOnly: true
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
