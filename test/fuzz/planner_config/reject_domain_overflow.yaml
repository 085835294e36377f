dds:
  domain_id: 999999999999
