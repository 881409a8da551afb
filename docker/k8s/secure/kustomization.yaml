# TLS and a bearer token on top of docker/k8s: kubectl apply -k docker/k8s/secure
# Create the secrets first (nothing secret is in the repository):
#   kubectl create secret tls geodesic-tls --cert=server.crt --key=server.key
#   kubectl create secret generic geodesic-tls-ca --from-file=ca.crt=ca.crt
#   kubectl create secret generic geodesic-token --from-file=token=token
# A rotated token secret reaches the pods' mounted file within the kubelet's sync period; the
# server re-reads the file when it changes, without a restart.
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../deployment.yaml
  - ../service.yaml
patches:
  - path: deployment-patch.yaml
