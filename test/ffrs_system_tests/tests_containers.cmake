# Containers: the image's entry point run on the host against the host-built tools
# (no podman; the end-to-end container test is scripts/test_containers.sh, a separate CI step).
add_test(NAME containers_entrypoint
  COMMAND ${Python3_EXECUTABLE} ${FFRS_REPO}/docker/test/test_entrypoint.py
    --repo ${FFRS_REPO} --dds-bin ${FFRS_DDS_BIN} --fleet-bin ${FFRS_FLEET_BIN} --domain 86)
set_tests_properties(containers_entrypoint PROPERTIES ENVIRONMENT "${FFRS_ENV}" TIMEOUT 120)
