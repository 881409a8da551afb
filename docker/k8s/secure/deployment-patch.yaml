# Strategic-merge patch of docker/k8s/deployment.yaml: mounts the TLS and token secrets
# read-only and names them to the server. Kubernetes' native gRPC probes cannot speak TLS, so
# the probes run the image's CLI instead (health needs no token).
apiVersion: apps/v1
kind: Deployment
metadata:
  name: geodesic
spec:
  template:
    spec:
      volumes:
        - name: tls
          secret:
            secretName: geodesic-tls
            defaultMode: 0440
        - name: tls-ca
          secret:
            secretName: geodesic-tls-ca
            defaultMode: 0440
        - name: token
          secret:
            secretName: geodesic-token
            defaultMode: 0440
      securityContext:
        fsGroup: 10001  # the secret files are readable by uid 10001's group
      containers:
        - name: geodesic
          env:
            - name: GEODESIC_TLS_CERT
              value: /etc/geodesic/tls/tls.crt
            - name: GEODESIC_TLS_KEY
              value: /etc/geodesic/tls/tls.key
            # Mutual TLS: require client certificates signed by the CA.
            # - name: GEODESIC_TLS_CLIENT_CA
            #   value: /etc/geodesic/ca/ca.crt
            - name: GEODESIC_AUTH_TOKEN_FILE
              value: /etc/geodesic/token/token
          volumeMounts:
            - name: tls
              mountPath: /etc/geodesic/tls
              readOnly: true
            - name: tls-ca
              mountPath: /etc/geodesic/ca
              readOnly: true
            - name: token
              mountPath: /etc/geodesic/token
              readOnly: true
          readinessProbe:
            $patch: replace
            exec:
              command: ["/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051",
                        "--deadline", "2", "--tls-ca", "/etc/geodesic/ca/ca.crt",
                        "--tls-server-name", "geodesic"]
            periodSeconds: 5
            timeoutSeconds: 3
            failureThreshold: 2
          livenessProbe:
            $patch: replace
            exec:
              command: ["/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051",
                        "--deadline", "3", "--tls-ca", "/etc/geodesic/ca/ca.crt",
                        "--tls-server-name", "geodesic"]
            initialDelaySeconds: 10
            periodSeconds: 10
            timeoutSeconds: 5
            failureThreshold: 3
          startupProbe:
            $patch: replace
            exec:
              command: ["/usr/local/bin/geodesic", "health", "--server", "127.0.0.1:50051",
                        "--deadline", "2", "--tls-ca", "/etc/geodesic/ca/ca.crt",
                        "--tls-server-name", "geodesic"]
            periodSeconds: 2
            failureThreshold: 30
