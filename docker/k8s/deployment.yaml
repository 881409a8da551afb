# The geodesic solver service: a Deployment of stateless replicas behind the headless Service in
# service.yaml. Clients balance across pods themselves (gRPC round_robin over the DNS A records),
# which is why the Service is headless: a ClusterIP would pin each long-lived HTTP/2 connection,
# and so all of a client's calls, to one pod. See docker/README.md.
#
#   kubectl apply -f docker/k8s/
apiVersion: apps/v1
kind: Deployment
metadata:
  name: geodesic
  labels:
    app.kubernetes.io/name: geodesic
    app.kubernetes.io/component: solver
spec:
  replicas: 3
  selector:
    matchLabels:
      app.kubernetes.io/name: geodesic
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: geodesic
        app.kubernetes.io/component: solver
    spec:
      # SIGTERM -> NOT_SERVING, in-flight calls drain for up to the server's grace period, then
      # exit 0. This must exceed the preStop pause plus the server's drain grace.
      terminationGracePeriodSeconds: 45
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: geodesic
          # Built by docker/build-image.sh; push it to your registry and name it here.
          image: localhost/geodesic:latest
          imagePullPolicy: IfNotPresent
          args:
            # Clients re-resolve DNS when a connection ends: closing every connection after a
            # few minutes (with a grace for calls in flight) makes long-lived clients pick up
            # pods added by a scale-up or a rollout.
            - --max-connection-age-ms=300000
            - --max-connection-age-grace-ms=60000
            # Drain in-flight calls for up to 30 s on SIGTERM (within terminationGracePeriodSeconds).
            - --shutdown-grace-seconds=30
          env:
            - name: GEODESIC_LISTEN
              value: "0.0.0.0:50051"
          ports:
            - name: grpc
              containerPort: 50051
              protocol: TCP
          # Native gRPC probes (Kubernetes >= 1.24) call grpc.health.v1.Health/Check.
          readinessProbe:
            grpc:
              port: 50051
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            grpc:
              port: 50051
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          startupProbe:
            grpc:
              port: 50051
            periodSeconds: 2
            failureThreshold: 30
          lifecycle:
            # Give endpoint and DNS removal time to reach clients before the server stops
            # accepting new calls.
            preStop:
              exec:
                command: ["/bin/sleep", "5"]
          resources:
            # A solve is single-threaded (Ipopt + MUMPS); the server runs a few at once.
            requests:
              cpu: 500m
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          securityContext:
            runAsNonRoot: true
            runAsUser: 10001
            runAsGroup: 10001
            readOnlyRootFilesystem: true
            allowPrivilegeEscalation: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            # The root filesystem is read-only; scratch space for anything that wants /tmp.
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: tmp
          emptyDir:
            sizeLimit: 64Mi
