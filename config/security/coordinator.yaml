# ffrs_coordinator secured (DDS Security): every other key keeps its default
# (config/coordinator.yaml). Used by docker/compose.secure.yaml; keystore at /opt/ffrs/keystore.
dds:
  security: {keystore: /opt/ffrs/keystore, identity: coordinator}
