# ffrs_planner secured (DDS Security): every other key keeps its default (config/planner.yaml).
# Used by docker/compose.secure.yaml; the keystore is mounted at /opt/ffrs/keystore
# (scripts/make_keystore.sh --out KEYSTORE; the container sees ca/, governance.p7s, planner/).
dds:
  security: {keystore: /opt/ffrs/keystore, identity: planner}
