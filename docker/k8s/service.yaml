# Headless Service: DNS for geodesic.<namespace>.svc.cluster.local answers with one A record per
# ready pod, and clients balance across them with gRPC's round_robin policy:
#   geodesic --server dns:///geodesic.<namespace>.svc.cluster.local:50051 ...
# (the CLI selects round_robin for dns:/// targets; other gRPC clients set it in their service
# config: {"loadBalancingConfig": [{"round_robin": {}}]}).
apiVersion: v1
kind: Service
metadata:
  name: geodesic
  labels:
    app.kubernetes.io/name: geodesic
spec:
  clusterIP: None
  selector:
    app.kubernetes.io/name: geodesic
  ports:
    - name: grpc
      port: 50051
      targetPort: grpc
      protocol: TCP
      appProtocol: grpc
