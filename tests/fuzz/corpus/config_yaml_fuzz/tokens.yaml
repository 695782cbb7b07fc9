tokens:
  - principal: robot-1
    token: 0123456789abcdef0123
  - principal: lab@example
    token: fedcba9876543210fedc
